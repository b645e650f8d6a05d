// IMPL-EX error control of the quasi-static analysis (quasistatic.hpp,
// docs/validation.md "IMPL-EX"): the extrapolation ratio of a step, its error
// over every link (Love–Weber), and the corrections at the step's load.
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "analysis/elastic_constants.hpp"
#include "analysis/love_weber.hpp"
#include "analysis/quasistatic.hpp"
#include "elements/particle_link.hpp"

namespace linkfem {

double QuasiStaticSolver::extrapolation_ratio(const StepResult& last, int segment, double planned) const {
  if (last.segment != segment) return 0.0;
  return last.increment != 0 ? std::abs(planned / last.increment) : 1.0;
}

Vec6 QuasiStaticSolver::love_weber_stress(Vec u, const Evaluation& how) {
  LoveWeberSum sum;
  assembler_->for_each_link(u, how, [&](const LinkState& ls) { sum.add(ls); });
  return sum.stress(model_.comm, model_.volume);
}

double QuasiStaticSolver::extrapolation_error(Vec u, const StepResult& r, double peak) {
  // Both passes write the same trial history (the implicit update).
  const Vec6 implicit = love_weber_stress(u, Evaluation::implicit(TangentKind::Elastic));
  const Vec6 extrapolated = love_weber_stress(u, evaluation());
  const double scale = std::max(peak, r.S.norm());
  return scale > 0 ? (implicit - extrapolated).norm() / scale : 0.0;
}

bool QuasiStaticSolver::relax(long step, double peak, int max_solves, StepResult* r, PetscInt* its, PetscInt* lits,
                              int* solves, std::string* why) {
  // The load held and the history of the last solution taken as the one the
  // stress comes from (ratio 0): a secant fixed-point iteration towards the
  // implicit equilibrium at this load, one linear solve each. It converges as
  // damage is monotone and bounded; a snap-back the driven strain jumps past
  // is passed here, the energy it releases counted as dissipated.
  const double ratio = implex_ratio_;
  implex_ratio_ = 0;
  double previous = r->implex_error;
  for (int k = 1; k <= max_solves; ++k) {
    *solves = k;
    history_.relax();
    LF_PETSC(VecCopy(x_, xbar_));
    PetscInt n = 0, l = 0;
    const SNESConvergedReason reason = solve_step(step, &n, &l);
    *its += n, *lits += l;
    ++work_stats_.relaxations;
    if (reason <= 0) {
      *why = "IMPL-EX correction " + std::to_string(k) + ": " + rejection_reason(reason, n);
      implex_ratio_ = ratio;
      return false;
    }
    LF_PETSC(MatMult(M_, x_, work_));
    *r = evaluate_state(work_);
    // The corrections contract by ρ = e_k / e_(k−1): what they would still
    // change is e_k ρ/(1 − ρ), so the state is e_k/(1 − ρ) from the fixed point.
    const double e = extrapolation_error(work_, *r, peak);
    const double rho = previous > 0 ? e / previous : 0.0;
    previous = e;
    r->implex_error = rho < 1 ? e / (1 - rho) : std::numeric_limits<double>::infinity();
    if (r->implex_error <= settings_.implex_tolerance) {
      implex_ratio_ = ratio;
      return true;
    }
    // At the contraction seen, the corrections left would not reach the
    // tolerance (e ρ^m ≤ tol (1 − ρ)): the step is cut now, not after them all.
    // Not contracting after three: cut as well.
    if (k >= 2 && max_solves < kMaxRelaxations) {
      const double tol = settings_.implex_tolerance;
      const bool hopeless = rho >= 1 ? k >= 3
                                     : k + std::log(tol * (1 - rho) / e) / std::log(std::max(rho, 1e-300)) > max_solves;
      if (hopeless) break;
    }
  }
  implex_ratio_ = ratio;
  // At the smallest step the corrections can cycle (a link switching between
  // an open and a closed crack, or slip directions) with the change per
  // correction still small: such a step is accepted, its error in steps.csv
  // and a notice; a larger one fails the step.
  if (max_solves == kMaxRelaxations && previous <= kCycleTolerance * settings_.implex_tolerance) {
    r->implex_error = previous;
    if (notice_) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "accepted: step %ld, IMPL-EX corrections cycle at the smallest step (last change %.3g, "
                    "tolerance %.3g)",
                    step, previous, settings_.implex_tolerance);
      notice_(text);
    }
    return true;
  }
  char text[160];
  std::snprintf(text, sizeof text, "IMPL-EX error %.3g > %.3g after %d corrections at this load",
                r->implex_error, settings_.implex_tolerance, *solves);
  *why = text;
  return false;
}

}  // namespace linkfem
