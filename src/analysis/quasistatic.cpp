#include "analysis/quasistatic.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "analysis/elastic_constants.hpp"
#include "analysis/quasistatic_step_controller.hpp"
#include "elements/particle_link.hpp"
#include "fem/affine_field.hpp"
#include "fem/linear_solver.hpp"
#include "fem/nonfinite.hpp"

namespace linkfem {

QuasiStaticSolver::QuasiStaticSolver(const Model& model, QuasiStaticSettings settings)
    : model_(model), settings_(settings), history_(model), jacobian_kind_(settings.tangent) {
  // IMPL-EX follows the peak under the driven strain: for the extrapolated
  // damage, fixed within a step, the energy constraint of dissipation control
  // has no solution that releases energy (tried: the strain runs off to where
  // the cell is elastic again). A snap-back is passed in steps of min_factor.
  implex_ = settings_.integration == Integration::Implex;
  if (implex_) settings_.dissipation_after_peak = false;
  assembler_ = std::make_unique<Assembler>(model_, history_);
  e0_ = PetscInt(kDofsPerNode * model_.control_node);
  for (int r = 0; r + 1 < int(model_.node_begin.size()); ++r)
    if (model_.control_node >= model_.node_begin[r] && model_.control_node < model_.node_begin[r + 1])
      control_owner_ = r;

  Kg_ = assembler_->create_matrix();
  // Mᵀ K M, reassembled at every Jacobian; the consistent tangent of a
  // damaged, plastic link is not symmetric.
  Kr_ = assembler_->create_reassembled_matrix();
  LF_PETSC(MatSetOption(Kr_, MAT_SYMMETRY_ETERNAL, PETSC_FALSE));
  LF_PETSC(MatSetOption(Kr_, MAT_SYMMETRIC, PETSC_FALSE));
  x_ = assembler_->create_vector();
  xc_ = assembler_->create_vector();
  xp_ = assembler_->create_vector();
  u_ = assembler_->create_vector();
  fint_ = assembler_->create_vector();
  xbar_ = assembler_->create_vector();
  work_ = assembler_->create_vector();
  LF_PETSC(VecZeroEntries(x_));
  LF_PETSC(VecZeroEntries(xc_));
  LF_PETSC(VecZeroEntries(u_));
  LF_PETSC(VecZeroEntries(xbar_));

  // The elastic stiffness at u = 0 gives the stabilisation shift (docs/model.md §1:
  // zero-energy modes; it stays fixed, so the preconditioner is scale-consistent
  // through the whole softening) and the diagonal of the prescribed rows.
  assembler_->assemble(u_, nullptr, Kg_, TangentKind::Elastic);
  {
    const Constraints c = make_constraints(model_, {}, Kg_);
    diag_ = c.diagonal;
    PetscMat Kc = constrained_copy(Kg_, c);
    PetscMat P0 = stabilised_copy(model_, Kg_, Kc, c, settings_.stabilization);
    PetscVec dk;
    LF_PETSC(MatCreateVecs(Kg_, shift_.out(), dk.out()));
    LF_PETSC(MatGetDiagonal(P0, shift_));
    LF_PETSC(MatGetDiagonal(Kc, dk));
    LF_PETSC(VecAXPY(shift_, -1.0, dk));
  }

  build_frame_map();
  assembler_->assemble(u_, nullptr, Kr_, TangentKind::Elastic);  // M = I here
  LF_PETSC(MatDuplicate(Kr_, MAT_COPY_VALUES, J_.out()));
  LF_PETSC(MatDuplicate(Kr_, MAT_COPY_VALUES, P_.out()));
  for (Mat A : {J_.get(), P_.get()}) {
    LF_PETSC(MatSetOption(A, MAT_KEEP_NONZERO_PATTERN, PETSC_TRUE));
    LF_PETSC(MatSetOption(A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  }
  {
    // For AMG (-pc_type gamg): the rigid-body motions of the particles. The
    // rotated frame M changes only the control node, where the modes are zero.
    PetscNullSpace nsp = rigid_body_modes(model_, P_);
    LF_PETSC(MatSetNearNullSpace(P_, nsp));
  }

  // SNES: Newton with line search. Implicitly: GMRES (the consistent tangent
  // is nonsymmetric, indefinite after the peak), right-preconditioned so that
  // it converges on the true residual (the preconditioned one carries the
  // zero-energy modes amplified by 1/ε), modified Gram-Schmidt (classical loses
  // orthogonality on these nearly singular Jacobians), restart 60. The
  // preconditioner is the stabilised Jacobian, factorised for the smallest
  // cells (a 3D periodic cell fills its factor almost densely) and a field split
  // with GAMG on the particles beyond (bench/RESULTS.md, "Quasi-static"); a
  // solve the iterative one cannot finish is retried with the factorisation on
  // cells small enough (fallback_direct()). Command-line options override all.
  LF_PETSC(SNESCreate(model_.comm, snes_.out()));
  LF_PETSC(SNESSetType(snes_, SNESNEWTONLS));
  LF_PETSC(SNESSetFunction(snes_, nullptr, &QuasiStaticSolver::form_function, this));
  LF_PETSC(SNESSetJacobian(snes_, J_, P_, &QuasiStaticSolver::form_jacobian, this));
  LF_PETSC(SNESSetConvergenceTest(snes_, &QuasiStaticSolver::converged, this, nullptr));
  KSP ksp;
  LF_PETSC(SNESGetKSP(snes_, &ksp));
  if (implex_) {
    // The IMPL-EX tangent is the secant of the extrapolated history,
    // symmetric and, with the prescribed rows eliminated, positive definite
    // (semi-definite on the zero-energy modes, which the stabilised
    // preconditioner keeps away): CG, converging on the true residual.
    for (Mat A : {J_.get(), P_.get()}) LF_PETSC(MatSetOption(A, MAT_SYMMETRIC, PETSC_TRUE));
    LF_PETSC(KSPSetType(ksp, KSPCG));
    LF_PETSC(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED));
  } else {
    LF_PETSC(KSPSetType(ksp, KSPGMRES));
    LF_PETSC(KSPSetPCSide(ksp, PC_RIGHT));
    LF_PETSC(KSPGMRESSetOrthogonalization(ksp, KSPGMRESModifiedGramSchmidtOrthogonalization));
    LF_PETSC(KSPGMRESSetRestart(ksp, 60));
  }
  LF_PETSC(KSPSetTolerances(ksp, 1e-10, 1e-300, PETSC_DEFAULT, 500));
  PC pc;
  LF_PETSC(KSPGetPC(ksp, &pc));
  if (model_.n_nodes() * kDofsPerNode <= kDirectDofs)
    use_direct_factorisation(pc);
  else
    use_split_preconditioner(pc);
  // Read now so that solver_description() names what the options chose; run()
  // reads them again after setting its tolerances.
  LF_PETSC(SNESSetFromOptions(snes_));
}

QuasiStaticSolver::~QuasiStaticSolver() = default;

std::string QuasiStaticSolver::solver_description() const {
  SNESType st;
  LF_PETSC(SNESGetType(snes_, &st));
  KSP ksp;
  LF_PETSC(SNESGetKSP(snes_, &ksp));
  KSPType kt;
  LF_PETSC(KSPGetType(ksp, &kt));
  PC pc;
  LF_PETSC(KSPGetPC(ksp, &pc));
  PCType pt;
  LF_PETSC(PCGetType(pc, &pt));
  PetscBool shell = PETSC_FALSE;
  LF_PETSC(PetscObjectTypeCompare((PetscObject)pc, PCSHELL, &shell));
  const char* name = nullptr;
  if (shell) LF_PETSC(PCShellGetName(pc, &name));
  return std::string(st) + " / " + kt + " + " + (name ? std::string("GAMG, ") + name : std::string(pt));
}

std::string QuasiStaticSolver::rejection_reason(SNESConvergedReason reason, PetscInt its) const {
  std::string why = std::string(SNESConvergedReasons[reason]) + " after " + std::to_string(its) +
                    " Newton iteration" + (its == 1 ? "" : "s");
  if (reason == SNES_DIVERGED_LINEAR_SOLVE) {
    KSP ksp;
    KSPConvergedReason kr;
    LF_PETSC(SNESGetKSP(snes_, &ksp));
    LF_PETSC(KSPGetConvergedReason(ksp, &kr));
    why += ", linear solver " + std::string(KSPConvergedReasons[kr]);
  }
  if (!fault_.empty()) why += ": " + fault_;
  return why;
}

StepResult QuasiStaticSolver::evaluate_state(Vec u) {
  StepResult r;
  assembler_->assemble(u, fint_, nullptr, implex_ ? evaluation() : Evaluation::implicit(settings_.tangent));
  r.E = control_values(u);
  r.S = control_values(fint_) / model_.volume;
  r.S_frame = frame_.R.transpose() * r.S;
  double acc[4] = {0, 0, 0, 0};  // stored energy, damaged, broken, dissipated by the links
  assembler_->for_each_link(u, [&](const LinkState& ls) {
    const auto& pl = ls.link->element->link();
    const LinkMaterial& m = *ls.link->material;
    const double* h = history_.trial(ls.index);
    const Vec3 elastic = ls.strain - m.inelastic_strain(h);
    acc[0] += 0.5 * pl.area() * pl.length() * ls.stress.dot(elastic);
    if (m.damage(h) > 0) acc[1] += 1;
    if (m.broken(h)) acc[2] += 1;
    acc[3] += pl.area() * pl.length() * m.dissipation(h);
  });
  MPI_Allreduce(MPI_IN_PLACE, acc, 4, MPI_DOUBLE, MPI_SUM, model_.comm);
  r.w_links = acc[3] / model_.volume;
  r.w_stored = acc[0] / model_.volume;
  r.n_damaged = long(acc[1]);
  r.n_broken = long(acc[2]);
  return r;
}

void QuasiStaticSolver::restore(const QuasiStaticProgress& p, const std::vector<double>& xc,
                                const std::vector<double>& xp, const std::vector<double>& history,
                                const std::vector<double>& previous) {
  PetscInt n = 0;
  LF_PETSC(VecGetLocalSize(xc_, &n));
  if (PetscInt(xc.size()) != n || PetscInt(xp.size()) != n || history.size() != history_.committed_data().size() ||
      (!previous.empty() && previous.size() != history.size()))
    throw std::runtime_error("restart: the checkpoint does not match this model's sizes on this rank");
  for (auto [v, src] : {std::pair{xc_.get(), &xc}, std::pair{xp_.get(), &xp}}) {
    PetscScalar* a;
    LF_PETSC(VecGetArray(v, &a));
    std::copy(src->begin(), src->end(), a);
    LF_PETSC(VecRestoreArray(v, &a));
  }
  history_.committed_data() = history;
  history_.previous_data() = previous.empty() ? history : previous;
  history_.rollback();
  progress_ = p;
  resume_ = true;
}

void QuasiStaticSolver::set_tolerances(const std::vector<LoadSegment>& segments) {
  // Residual tolerance: a fraction of the force a typical link carries at the
  // largest strain of the load path (the residual rows are forces, or stress × V
  // on the free control rows).
  double kmax = 0, area = 0, emax = 0;
  for (const auto& l : model_.links) {
    kmax = std::max(kmax, l.material->elastic_stiffness()(0, 0));
    area = std::max(area, l.element->link().area());
  }
  MPI_Allreduce(MPI_IN_PLACE, &kmax, 1, MPI_DOUBLE, MPI_MAX, model_.comm);
  MPI_Allreduce(MPI_IN_PLACE, &area, 1, MPI_DOUBLE, MPI_MAX, model_.comm);
  for (const auto& s : segments) emax = std::max({emax, std::abs(s.target), s.target_all.cwiseAbs().maxCoeff()});
  link_stiffness_ = kmax;
  const double f_scale = kmax * area * (emax > 0 ? emax : 1.0);
  LF_PETSC(SNESSetTolerances(snes_, 1e-10 * f_scale, 1e-9, 1e-14, 25, 100000));
  {
    // The linear solve stops below the Newton tolerance in absolute terms
    // too: a Newton iteration that starts just above it would otherwise ask
    // the Krylov solver for 1e-10 of an already tiny residual, below rounding.
    // IMPL-EX's step problem is linear between contact switches, so its
    // residual after the update is the linear one: 0.3 of the Newton
    // tolerance ends it; the implicit Newton keeps a margin for its
    // quadratic term.
    KSP ksp;
    LF_PETSC(SNESGetKSP(snes_, &ksp));
    const double below = implex_ ? 0.3 : 1e-2;
    LF_PETSC(KSPSetTolerances(ksp, PETSC_DEFAULT, below * 1e-10 * f_scale, PETSC_DEFAULT, PETSC_DEFAULT));
  }
  LF_PETSC(SNESSetFromOptions(snes_));
  // The line search and iteration limit chosen (in code or by options), put
  // back after every fallback attempt.
  SNESLineSearch ls;
  SNESLineSearchType t;
  LF_PETSC(SNESGetLineSearch(snes_, &ls));
  LF_PETSC(SNESLineSearchGetType(ls, &t));
  line_search_ = t;
  LF_PETSC(SNESGetTolerances(snes_, nullptr, nullptr, nullptr, &max_it_, nullptr));
}

void QuasiStaticSolver::begin_segment(const LoadSegment& seg, bool resuming) {
  if (resuming) LF_PETSC(VecCopy(xc_, x_));  // set_frame() rebuilds xc_ from u_
  set_frame(seg.frame);
  strain_rows_ = rows_;
  if (resuming) {
    LF_PETSC(VecCopy(x_, xc_));
    LF_PETSC(MatMult(M_, xc_, u_));
  }
}

void QuasiStaticSolver::use_control(bool dissipation) {
  dissipation_ = dissipation;
  rows_ = strain_rows_;
  // Under dissipation control the driven row holds the energy constraint.
  if (dissipation) rows_.erase(std::remove(rows_.begin(), rows_.end(), e0_ + frame_.driven), rows_.end());
}

void QuasiStaticSolver::predict(const StepPlan& plan, const StepController& ctl) {
  const StepResult& last = ctl.last();
  const double ratio = implex_ ? extrapolation_ratio(last, int(ctl.progress().segment + 1), plan.increment) : 0.0;
  LF_PETSC(VecCopy(xc_, x_));
  if (plan.dissipation) {
    // The constraint on the committed pair (ε'_k, S'_k).
    dis_S_ = last.S_load;
    dis_eps_ = last.E_load;
    dis_tau_ = plan.tau;
    dis_scale_ = diag_ / std::max(ctl.peak(), 1e-300);
    // Predictor: the last increment, scaled to the energy asked for now, so
    // that Newton starts on the branch the path is following (a start at the
    // committed state can converge to a spurious elastic solution, e.g. the
    // cracks closing in compression, which the constraint also admits).
    if (plan.tau_previous > 0) {
      LF_PETSC(VecAXPY(x_, plan.tau / plan.tau_previous, xc_));
      LF_PETSC(VecAXPY(x_, -plan.tau / plan.tau_previous, xp_));
    }
  } else {
    // Predictor: the committed state with the new prescribed values, the
    // particles carried along by the affine field of the frame-strain
    // increment (see affine_field.hpp: without it the links across the
    // boundary take the whole increment and start Newton past their peak).
    // IMPL-EX continues the last increment instead, scaled to this one: past
    // the peak the cell opens its cracks, which the affine field does not
    // (its links then start on the wrong side of the contact switch of (20)).
    // Its step problem is convex, so the predictor moves only the start.
    if (ratio > 0 && last.increment != 0) LF_PETSC(VecAXPBYPCZ(x_, -ratio, 1.0 + ratio, 0.0, xp_, xc_));
    const Vec6 before = control_values(x_);
    set_control_values(x_, plan.target, plan.prescribed);
    add_affine_field(model_, x_, frame_.R * (control_values(x_) - before));
  }
  LF_PETSC(VecCopy(x_, xbar_));
  if (implex_) implex_ratio_ = ratio;
  // The free frame-stress rows (V × stress) to 1e-9 of the stress level,
  // which is at most the peak: never more than 1e-9 of the final peak.
  free_tolerance_ = kFreeStressTolerance * model_.volume *
                    std::max({ctl.peak(), std::abs(last.S_load), 1e-2 * link_stiffness_ * plan.strain_level});
}

QuasiStaticSolver::Trial QuasiStaticSolver::solve_and_judge(const StepPlan& plan, StepController& ctl) {
  Trial t;
  const long step = ctl.progress().step + 1;
  PetscInt its = 0, lits = 0;
  const SNESConvergedReason reason = solve_step(step, &its, &lits);
  const bool forced = ctl.take_forced_cut();
  t.ok = reason > 0 && !forced;
  if (t.ok) {
    LF_PETSC(MatMult(M_, x_, work_));
    t.r = evaluate_state(work_);
    t.x = control_values(x_);
  }
  if (t.ok && plan.dissipation) {
    // A step that leaves the loading quadrant or releases no energy is a
    // spurious solution of the constraint.
    const StepResult& last = ctl.last();
    const int kd = ctl.driven();
    const double w = last.w_ext + 0.5 * (last.S + t.r.S).dot(t.r.E - last.E) - t.r.w_stored;
    t.ok = ctl.admissible(t.x[kd], t.r.S_frame[kd], w);
  }
  std::string implex_why;
  int corrections = 0;
  if (t.ok && implex_) {
    // Over the tolerance: corrected at the same load, a few times on a
    // normal step (more and the step is cut), up to kMaxRelaxations at the
    // smallest one (snap-backs).
    t.r.implex_error = extrapolation_error(work_, t.r, ctl.peak());
    if (t.r.implex_error > settings_.implex_tolerance) {
      t.ok = relax(step, ctl.peak(), ctl.at_smallest_step() ? kMaxRelaxations : kStepRelaxations, &t.r, &its,
                   &lits, &corrections, &implex_why);
      t.x = control_values(x_);  // the free frame strains moved with the corrections
    }
  }
  t.r.snes_its = int(its);
  t.r.ksp_its = int(lits);
  t.r.corrections = corrections;
  t.r.reason = SNESConvergedReasons[reason];
  if (!t.ok)
    t.why = reason <= 0           ? rejection_reason(reason, its)
            : forced              ? std::string("forced by force_cut_step")
            : !implex_why.empty() ? implex_why
                                  : std::string("spurious solution of the dissipation constraint");
  t.stalled = reason <= 0 && fault_.empty() && stalled_newton(reason);
  return t;
}

void QuasiStaticSolver::commit() {
  LF_PETSC(VecCopy(work_, u_));
  history_.commit();
  LF_PETSC(VecCopy(xc_, xp_));
  LF_PETSC(VecCopy(x_, xc_));
}

QuasiStaticOutcome QuasiStaticSolver::run(const std::vector<LoadSegment>& segments,
                                          const std::function<void(const StepResult&)>& on_step,
                                          std::string* message) {
  set_tolerances(segments);
  // A restart (restore()) goes on inside the segment it stopped in, from the
  // loop state of its last committed step.
  const bool resume = std::exchange(resume_, false);
  implex_ratio_ = 0;
  StepController ctl(settings_);
  StepResult last = resume ? progress_.last : evaluate_state(u_);
  long step = resume ? progress_.step : 0;
  for (size_t si = resume ? progress_.segment : 0; si < segments.size(); ++si) {
    const bool resuming = resume && si == progress_.segment;
    begin_segment(segments[si], resuming);
    if (resuming)
      ctl.resume_segment(segments[si], progress_);
    else
      ctl.begin_segment(si, segments[si], control_values(xc_), last, step);
    use_control(ctl.dissipation());
    while (!ctl.segment_done(control_values(xc_))) {
      const StepPlan plan = ctl.plan();
      predict(plan, ctl);
      const Trial t = solve_and_judge(plan, ctl);
      if (t.ok && ctl.overshoots(t.x)) {
        // Past the target under dissipation control: the rest under strain control.
        history_.abandon_step();
        use_control(false);
        continue;
      }
      if (!t.ok) {
        history_.abandon_step();
        const StepController::Rejection what = ctl.reject(t.why, t.stalled);
        if (notice_ && !what.notice.empty()) notice_(what.notice);
        if (message && !what.message.empty()) *message = what.message;
        if (what.next == StepController::Next::Separated) return QuasiStaticOutcome::Separated;
        if (what.next == StepController::Next::TooSmall) return QuasiStaticOutcome::StepTooSmall;
        use_control(ctl.dissipation());
        continue;
      }
      commit();
      const StepResult r = ctl.accept(t.r, plan, t.x);
      use_control(ctl.dissipation());
      // The loop state after this step, complete before on_step() sees it (a
      // checkpoint written there restarts exactly here).
      progress_ = ctl.progress();
      on_step(r);
      if (ctl.stop()) {
        if (message) *message = ctl.stop_message();
        return QuasiStaticOutcome::Stopped;
      }
    }
    use_control(false);
    last = ctl.last();
    step = ctl.progress().step;
  }
  return QuasiStaticOutcome::Completed;
}

}  // namespace linkfem
