#pragma once
/// The homogenization's outputs: homogenization.json (keys listed in README) and
/// the human summary.
#include <string>

#include "analysis/homogenization.hpp"
#include "model/model.hpp"
#include "model/model_input.hpp"

namespace linkfem {

void write_homogenization_json(const std::string& path, const Model& m, const HomogenizationResult& r);
std::string homogenization_summary(const Model& m, const ModelInput& in, const HomogenizationResult& r);

}  // namespace linkfem
