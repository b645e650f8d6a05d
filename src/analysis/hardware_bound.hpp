#pragma once
/// The homogenization's phases against the machine's memory bandwidth,
/// measured in the same run (-linkfem_hardware_bound): a STREAM-like triad on
/// every rank at once (their sum: the bound of the ranks together), the time of
/// one SpMV of the stored matrix, and the phases expressed in those units.
#include <map>
#include <string>

#include <petscmat.h>

#include "model/model.hpp"

namespace linkfem {

/// Keys (bench/RESULTS.md, "Hardware bound"): triad_GBps, spmv_s, spmv_bytes, spmv_GBps,
/// spmv_fraction_of_bound, spmv_matrix_nonzeros, solve_in_spmv,
/// spmv_per_iteration, solver_setup_in_spmv, assembly_bytes, assembly_GBps,
/// assembly_fraction_of_bound. `timings` are the run's phases so far (s),
/// `iterations` the Krylov iterations of all solves, `assembled_nonzeros`
/// the entries of the assembled K. Collective.
std::map<std::string, double> measure_hardware_bound(const Model& m, Mat P, const std::map<std::string, double>& timings,
                                                     double iterations, double assembled_nonzeros);

}  // namespace linkfem
