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
  /// The trial history becomes the committed one; the committed one before
  /// the step becomes previous.
  void commit() {
    if (relaxing_) {
      previous_.swap(step_start_);
      relaxing_ = false;
    } else {
      previous_.swap(committed_);
    }
    committed_ = trial_;
  }
  void rollback() { trial_ = committed_; }
  /// A relaxation inside a step (IMPL-EX at a fixed load, quasistatic.hpp):
  /// the trial history is taken as the committed one for the next solve of the
  /// same step, which commit() ends (previous is then the history before the
  /// step) and abandon_step() undoes.
  void relax() {
    if (!relaxing_) step_start_ = committed_;
    relaxing_ = true;
    committed_ = trial_;
  }
  /// Back to the history committed before the step (after rollback of its relaxations).
  void abandon_step() {
    if (relaxing_) committed_.swap(step_start_);
    relaxing_ = false;
    trial_ = committed_;
  }
  std::vector<double>& committed_data() { return committed_; }  ///< for restart
  std::vector<double>& previous_data() { return previous_; }    ///< for restart

 private:
  std::vector<size_t> offset_;
  std::vector<double> committed_, trial_, previous_, step_start_;
  bool relaxing_ = false;
};

}  // namespace linkfem
