#pragma once
/// The writers' copy of the solver's last committed step (results/solution_view.hpp):
/// this rank's rows of u and each link's strain and stress at it, taken once
/// per written step so that no writer evaluates a material or sees the solver.
#include <vector>

#include "analysis/quasistatic.hpp"
#include "results/solution_view.hpp"

namespace linkfem {

class CommittedSolution {
 public:
  /// Collective: copy the solver's last committed step.
  void capture(QuasiStaticSolver& solver);
  /// Valid until the next capture() and while the solver lives.
  SolutionView view() const { return {*model_, u_, *history_, links_}; }

 private:
  const Model* model_ = nullptr;
  const HistoryStore* history_ = nullptr;
  std::vector<double> u_;
  std::vector<LinkResult> links_;
};

}  // namespace linkfem
