#pragma once
/// Material history of this rank's links: committed (after the last converged
/// step) and trial (of the current iteration). Evaluations read committed and
/// write trial; commit() runs only after a converged step, a step cut discards
/// trial (docs/architecture.md, "Seams"). The history committed one step before that (previous)
/// is kept as well, for IMPL-EX's extrapolation (LinkMaterial::evaluate_extrapolated).
#include <vector>

#include "model/model.hpp"

namespace linkfem {

class HistoryStore {
 public:
  explicit HistoryStore(const Model& model);
  const double* committed(size_t link) const { return committed_.data() + offset_[link]; }
  const double* previous(size_t link) const { return previous_.data() + offset_[link]; }
  double* trial(size_t link) { return trial_.data() + offset_[link]; }
  const double* trial(size_t link) const { return trial_.data() + offset_[link]; }
  size_t size(size_t link) const { return offset_[link + 1] - offset_[link]; }
  void commit() {
    previous_.swap(committed_);
    committed_ = trial_;
  }
  void rollback() { trial_ = committed_; }
  std::vector<double>& committed_data() { return committed_; }  ///< for restart
  std::vector<double>& previous_data() { return previous_; }    ///< for restart

 private:
  std::vector<size_t> offset_;
  std::vector<double> committed_, trial_, previous_;
};

}  // namespace linkfem
