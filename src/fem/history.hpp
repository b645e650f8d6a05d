#pragma once
/// Material history of this rank's links: committed (after the last converged
/// step) and trial (of the current iteration). Evaluations read committed and
/// write trial; commit() runs only after a converged step, a step cut discards
/// trial (STYLE.md §5).
#include <vector>

#include "model/model.hpp"

namespace linkfem {

class HistoryStore {
 public:
  explicit HistoryStore(const Model& model);
  const double* committed(size_t link) const { return committed_.data() + offset_[link]; }
  double* trial(size_t link) { return trial_.data() + offset_[link]; }
  const double* trial(size_t link) const { return trial_.data() + offset_[link]; }
  size_t size(size_t link) const { return offset_[link + 1] - offset_[link]; }
  void commit() { committed_ = trial_; }
  void rollback() { trial_ = committed_; }
  std::vector<double>& committed_data() { return committed_; }  ///< for restart

 private:
  std::vector<size_t> offset_;
  std::vector<double> committed_, trial_;
};

}  // namespace linkfem
