#include "analysis/quasistatic.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "analysis/elastic_constants.hpp"
#include "elements/particle_link.hpp"
#include "fem/affine_field.hpp"
#include "fem/linear_solver.hpp"
#include "fem/nonfinite.hpp"

namespace linkfem {

namespace {

bool is_power_of_two_multiple(double lambda, double unit) {
  const double q = lambda / unit;
  return std::abs(q - std::round(q)) < 1e-9;
}

}  // namespace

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
  // The consistent tangent of a damaged, plastic link is not symmetric.
  LF_PETSC(MatSetOption(Kg_, MAT_SYMMETRY_ETERNAL, PETSC_FALSE));
  LF_PETSC(MatSetOption(Kg_, MAT_SYMMETRIC, PETSC_FALSE));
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

  // M = blockdiag(I, R): identity except the 6×6 control block (kept dense in
  // the pattern so that every frame fits the same structure).
  {
    PetscInt lo, hi, N;
    LF_PETSC(MatGetOwnershipRange(Kg_, &lo, &hi));
    LF_PETSC(MatGetSize(Kg_, &N, nullptr));
    // Block size 6 (one node): the products below inherit it, and GAMG, when
    // chosen with -pc_type gamg, aggregates nodes instead of single DOFs.
    LF_PETSC(MatCreate(model_.comm, M_.out()));
    LF_PETSC(MatSetSizes(M_, hi - lo, hi - lo, N, N));
    LF_PETSC(MatSetBlockSize(M_, kDofsPerNode));
    LF_PETSC(MatSetType(M_, MATAIJ));
    LF_PETSC(MatSeqAIJSetPreallocation(M_, 6, nullptr));
    LF_PETSC(MatMPIAIJSetPreallocation(M_, 6, nullptr, 6, nullptr));
    LF_PETSC(MatSetOption(M_, MAT_IGNORE_ZERO_ENTRIES, PETSC_FALSE));
    for (PetscInt r = lo; r < hi; ++r)
      if (r < e0_) LF_PETSC(MatSetValue(M_, r, r, 1.0, INSERT_VALUES));
    if (e0_ >= lo && e0_ < hi) {
      PetscInt idx[6];
      double one[36];
      for (int i = 0; i < 6; ++i) idx[i] = e0_ + i;
      for (int i = 0; i < 36; ++i) one[i] = (i % 7 == 0) ? 1.0 : 0.0;
      LF_PETSC(MatSetValues(M_, 6, idx, 6, idx, one, INSERT_VALUES));
    }
    LF_PETSC(MatAssemblyBegin(M_, MAT_FINAL_ASSEMBLY));
    LF_PETSC(MatAssemblyEnd(M_, MAT_FINAL_ASSEMBLY));
  }
  LF_PETSC(MatPtAP(Kg_, M_, MAT_INITIAL_MATRIX, 1.0, Kr_.out()));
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
  dis_tau_prev_ = p.dis_tau_prev;
  resume_ = true;
}

QuasiStaticOutcome QuasiStaticSolver::run(const std::vector<LoadSegment>& segments,
                                          const std::function<void(const StepResult&)>& on_step,
                                          std::string* message) {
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
  const double f_scale = kmax * area * (emax > 0 ? emax : 1.0);
  LF_PETSC(SNESSetTolerances(snes_, 1e-10 * f_scale, 1e-9, 1e-14, 25, 100000));
  {
    // The linear solve stops well below the Newton tolerance in absolute
    // terms too: a Newton iteration that starts just above it would otherwise
    // ask the Krylov solver for 1e-10 of an already tiny residual, below rounding.
    KSP ksp;
    LF_PETSC(SNESGetKSP(snes_, &ksp));
    LF_PETSC(KSPSetTolerances(ksp, PETSC_DEFAULT, 1e-2 * 1e-10 * f_scale, PETSC_DEFAULT, PETSC_DEFAULT));
  }
  LF_PETSC(SNESSetFromOptions(snes_));
  {
    // The line search and iteration limit chosen (in code or by options), put
    // back after every fallback attempt.
    SNESLineSearch ls;
    SNESLineSearchType t;
    LF_PETSC(SNESGetLineSearch(snes_, &ls));
    LF_PETSC(SNESLineSearchGetType(ls, &t));
    line_search_ = t;
    LF_PETSC(SNESGetTolerances(snes_, nullptr, nullptr, nullptr, &max_it_, nullptr));
  }

  // A restart (restore()) goes on inside the segment it stopped in, from the
  // loop state of its last committed step.
  const bool resume = resume_;
  resume_ = false;
  const bool implex = settings_.integration == Integration::Implex;
  implex_ratio_ = 0;
  StepResult last = resume ? progress_.last : evaluate_state(u_);
  long step = resume ? progress_.step : 0;
  for (size_t si = resume ? progress_.segment : 0; si < segments.size(); ++si) {
    const LoadSegment& seg = segments[si];
    const bool resuming = resume && si == progress_.segment;
    if (resuming) LF_PETSC(VecCopy(xc_, x_));  // set_frame() rebuilds xc_ from u_
    set_frame(seg.frame);
    if (resuming) {
      LF_PETSC(VecCopy(x_, xc_));
      LF_PETSC(MatMult(M_, xc_, u_));
    }
    dissipation_ = false;
    const std::vector<PetscInt> all_rows = rows_;
    const Vec6 eps_start = resuming ? progress_.eps_start : control_values(xc_);
    const int kd = seg.frame.driven;
    const double a0 = kd >= 0 ? eps_start[kd] : 0.0;
    const double dl = 1.0 / double(seg.steps);  // nominal increment of λ ∈ [0, 1]
    const bool loading = kd >= 0 && std::abs(seg.target) > std::abs(a0);
    const double dir = seg.target >= a0 ? 1.0 : -1.0;
    double peak = 0, tau0 = 0, tau_factor = 1;
    double lambda = 0, factor = std::min(1.0, settings_.control.max_factor);
    int easy = 0, cuts = 0;
    bool forced_done = false;
    long switched_at = -1;  // step after which strain control last handed over to dissipation control
    StepResult before_last = last;
    if (resuming) {
      const QuasiStaticProgress& p = progress_;
      peak = p.peak, tau0 = p.tau0, tau_factor = p.tau_factor;
      lambda = p.lambda, factor = p.factor, easy = p.easy;
      before_last = p.before_last;
      dissipation_ = p.dissipation;
      if (dissipation_) rows_.erase(std::remove(rows_.begin(), rows_.end(), e0_ + kd), rows_.end());
    }
    while (true) {
      double lam_next = lambda;
      if (dissipation_) {
        if (dir * (control_values(xc_)[kd] - seg.target) >= 0) break;
        // The constraint on the committed pair (ε'_k, S'_k).
        dis_S_ = last.S_load;
        dis_eps_ = last.E_load;
        dis_tau_ = tau0 * tau_factor;
        dis_scale_ = diag_ / std::max(peak, 1e-300);
        // Predictor: the last increment, scaled to the energy asked for now, so
        // that Newton starts on the branch the path is following (a start at the
        // committed state can converge to a spurious elastic solution, e.g. the
        // cracks closing in compression, which the constraint also admits).
        LF_PETSC(VecCopy(xc_, x_));
        if (dis_tau_prev_ > 0) {
          LF_PETSC(VecAXPY(x_, dis_tau_ / dis_tau_prev_, xc_));
          LF_PETSC(VecAXPY(x_, -dis_tau_ / dis_tau_prev_, xp_));
        }
        LF_PETSC(VecCopy(x_, xbar_));
      } else {
        if (lambda >= 1.0 - 1e-12) break;
        lam_next = std::min(1.0, lambda + factor * dl);
        // Predictor: the committed state with the new prescribed values, the
        // particles carried along by the affine field of the frame-strain
        // increment (see affine_field.hpp: without it the links across the
        // boundary take the whole increment and start Newton past their peak).
        Vec6 target = Vec6::Zero();
        std::vector<int> which;
        if (kd >= 0) {
          target[kd] = a0 + lam_next * (seg.target - a0);
          which = {kd};
        } else {
          target = eps_start + lam_next * (seg.target_all - eps_start);
          which = {0, 1, 2, 3, 4, 5};
        }
        LF_PETSC(VecCopy(xc_, x_));
        set_control_values(x_, target, which);
        add_affine_field(model_, x_, frame_.R * (control_values(x_) - control_values(xc_)));
        LF_PETSC(VecCopy(x_, xbar_));
      }
      if (implex) {
        const double planned = (lam_next - lambda) * (kd >= 0 ? seg.target - a0 : (seg.target_all - eps_start).norm());
        implex_ratio_ = extrapolation_ratio(last, int(si + 1), planned);
      }
      // The free frame-stress rows (V × stress) to 1e-9 of the stress level,
      // which is at most the peak: never more than 1e-9 of the final peak.
      {
        const double e_next = kd >= 0 ? std::abs(a0 + lam_next * (seg.target - a0)) : std::abs(last.E_load);
        free_tolerance_ =
            kFreeStressTolerance * model_.volume * std::max({peak, std::abs(last.S_load), 1e-2 * kmax * e_next});
      }
      PetscInt its = 0, lits = 0;
      SNESConvergedReason reason = solve_step(step + 1, &its, &lits);
      const bool forced = settings_.control.force_cut_step == step + 1 && !forced_done;
      bool ok = reason > 0 && !forced;
      StepResult r;
      if (ok) {
        LF_PETSC(MatMult(M_, x_, work_));
        r = evaluate_state(work_);
      }
      if (ok && dissipation_) {
        // A step that leaves the loading quadrant or releases no energy is a
        // spurious solution of the constraint: cut.
        const double e_new = control_values(x_)[kd];
        const double s_new = r.S_frame[kd];
        const double w_new = last.w_ext + 0.5 * (last.S + r.S).dot(r.E - last.E) - r.w_stored;
        if (dir * e_new <= 0 || dir * s_new < 0 || w_new < last.dissipated - 1e-12 * std::abs(last.w_ext))
          ok = false;
      }
      std::string implex_why;
      int relaxations = 0;
      if (ok && implex) {
        // Over the tolerance: corrected at the same load, a few times on a
        // normal step (more and the step is cut), without limit but
        // kMaxRelaxations at the smallest one (snap-backs).
        r.implex_error = extrapolation_error(work_, r, peak);
        const bool smallest = factor <= settings_.control.min_factor * (1 + 1e-12);
        if (r.implex_error > settings_.implex_tolerance)
          ok = relax(step + 1, peak, smallest ? kMaxRelaxations : kStepRelaxations, &r, &its, &lits, &relaxations,
                     &implex_why);
      }
      if (ok && dissipation_) {
        const double e_new = control_values(x_)[kd];
        if (dir * (e_new - seg.target) > 0) {
          // Finish the segment under strain control at the target.
          dissipation_ = false;
          rows_ = all_rows;
          history_.abandon_step();
          lambda = std::clamp((last.E_load - a0) / (seg.target - a0), 0.0, 1.0);
          factor = std::max((1.0 - lambda) / dl, settings_.control.min_factor);
          continue;
        }
      }
      if (!ok) {
        forced_done = forced_done || forced;
        history_.abandon_step();
        ++cuts;
        easy = 0;
        double& f = dissipation_ ? tau_factor : factor;
        const std::string why = reason <= 0 ? rejection_reason(reason, its)
                                : forced    ? std::string("forced by force_cut_step")
                                : !implex_why.empty() ? implex_why
                                            : std::string("spurious solution of the dissipation constraint");
        f *= 0.5;
        // Under dissipation control a stall of Newton (a fixed |F| or a cycle:
        // links whose solution lies on the kink of (34), see "Following the
        // softening" in docs/validation.md) is halved only a few times: below
        // that the energy increments it passes advance the path by almost
        // nothing (N = 400: stress changes of 1e-3 per step) and the step
        // fails at the minimum anyway, each attempt costing 25 + 50 Newton
        // iterations, while strain control's secant retry passes it.
        const bool stall = dissipation_ && reason <= 0 && fault_.empty() && stalled_newton(reason);
        const double floor =
            stall ? std::max(settings_.control.min_factor, settings_.control.dissipation_stall_factor)
                  : settings_.control.min_factor;
        const bool too_small = f < floor * (1 - 1e-12);
        if (notice_ && (!too_small || dissipation_)) {
          char size[64];
          std::snprintf(size, sizeof size, "%.6g", f);
          notice_("cut: step " + std::to_string(step + 1) + " rejected (" + why + "); " +
                  (too_small ? std::string("dissipation control ends") +
                                   (stall && floor > settings_.control.min_factor ? " (Newton stalls)" : "") +
                                   ", back to the driven strain"
                             : "retrying with " + std::string(size) +
                                   (dissipation_ ? " x the energy increment" : " x the nominal increment")));
        }
        if (too_small) {
          if (dissipation_) {
            // Dissipation control cannot go on (e.g. nothing left to release):
            // back to the driven strain from here.
            dissipation_ = false;
            rows_ = all_rows;
            lambda = std::clamp((last.E_load - a0) / (seg.target - a0), 0.0, 1.0);
            factor = std::min(1.0, settings_.control.max_factor);
            easy = 0;
            continue;
          }
          // Strain control stalls at a limit point (a peak or a snap-back the
          // stress has not yet fallen before): try dissipation control from
          // here, once per committed step, the energy of the last step as Δτ.
          const double g = 0.5 * (before_last.S_load * (last.E_load - before_last.E_load) -
                                  before_last.E_load * (last.S_load - before_last.S_load));
          if (loading && settings_.dissipation_after_peak && last.n_damaged > 0 && switched_at != step) {
            switched_at = step;
            dissipation_ = true;
            tau0 = g > 0 ? g : last.w_stored / 1024;
            dis_tau_prev_ = g > 0 ? g : 0.0;
            tau_factor = 1;
            easy = 0;
            rows_.erase(std::remove(rows_.begin(), rows_.end(), e0_ + kd), rows_.end());
            if (notice_) notice_("strain control stalls at step " + std::to_string(step + 1) + ": dissipation control from here");
            continue;
          }
          if (loading && peak > 0 && last.n_damaged > 0 &&
              std::abs(last.S_load) < settings_.separated_ratio * peak) {
            // The cell has come apart: what little stress is left cannot hold
            // the free macro strains (a crack through the cell makes them a
            // near-mechanism), and there is nothing more to follow.
            if (message) {
              char text[160];
              std::snprintf(text, sizeof text, "separated: |S_load| = %.3g x its peak %.6g", std::abs(last.S_load) / peak,
                            peak);
              *message = "load segment " + std::to_string(si + 1) + " " + text + " (< " +
                         std::to_string(settings_.separated_ratio) + "); step " + std::to_string(step + 1) +
                         " did not converge (" + why + ")";
            }
            return QuasiStaticOutcome::Separated;
          }
          if (message)
            *message = "step " + std::to_string(step + 1) + " of load segment " + std::to_string(si + 1) +
                       " (line " + std::to_string(seg.loc.line) + ") did not converge (" + why +
                       ") even with the minimum step " +
                       std::to_string(settings_.control.min_factor) + " x the nominal increment";
          return QuasiStaticOutcome::StepTooSmall;
        }
        continue;
      }
      // Accepted: the state at x (evaluated above, trial history), committed.
      LF_PETSC(VecCopy(work_, u_));
      history_.commit();
      dis_tau_prev_ = dissipation_ ? dis_tau_ : 0.0;
      LF_PETSC(VecCopy(xc_, xp_));
      LF_PETSC(VecCopy(x_, xc_));
      ++step;
      r.step = step;
      r.segment = int(si + 1);
      r.w_ext = last.w_ext + 0.5 * (last.S + r.S).dot(r.E - last.E);
      r.dissipated = r.w_ext - r.w_stored;
      r.dissipation_control = dissipation_;
      if (kd >= 0) {
        r.E_load = control_values(x_)[kd];
        r.S_load = r.S_frame[kd];
        r.increment = r.E_load - last.E_load;
      } else {
        Eigen::Index kmaxi = 0;
        (seg.target_all - eps_start).cwiseAbs().maxCoeff(&kmaxi);
        r.E_load = r.E[kmaxi];
        r.S_load = r.S[kmaxi];
        r.increment = (lam_next - lambda) * (seg.target_all - eps_start).norm();
      }
      r.snes_its = int(its);
      r.ksp_its = int(lits);
      r.cuts = cuts;
      r.corrections = relaxations;
      r.reason = SNESConvergedReasons[reason];
      before_last = last;
      last = r;
      lambda = lam_next;
      cuts = 0;
      // Growth: double after a run of easy steps; under strain control stay on
      // the grid of the doubled step so that the nominal load levels are reached exactly.
      // (IMPL-EX: and the extrapolation error is well below its tolerance.)
      const bool accurate = !implex || relaxations <= 1;
      easy = its <= settings_.control.easy_iterations && accurate ? easy + 1 : 0;
      if (dissipation_) {
        // Δτ may grow past its start value: once the crack runs, the cell mostly
        // unloads along its secant and each step releases far less energy than
        // the first post-peak step did (with Δτ capped at that, runs took
        // thousands of one-iteration steps). The cap is a fraction of the energy
        // still stored, which bounds what a step can release.
        const double tau_cap = std::max(tau0 * settings_.control.max_factor, r.w_stored / 16);
        if (easy >= settings_.control.grow_after && 2 * tau0 * tau_factor <= tau_cap * (1 + 1e-12)) {
          tau_factor *= 2;
          easy = 0;
        }
      } else if (easy >= settings_.control.grow_after &&
                 2 * factor <= settings_.control.max_factor * (1 + 1e-12) &&
                 is_power_of_two_multiple(lambda, 2 * factor * dl)) {
        factor *= 2;
        easy = 0;
      }
      bool stop = false;
      if (loading) {
        peak = std::max(peak, std::abs(r.S_load));
        if (settings_.stop_ratio > 0 && peak > 0 && std::abs(r.S_load) < settings_.stop_ratio * peak &&
            r.n_damaged > 0) {
          if (message)
            *message = "load segment " + std::to_string(si + 1) + ": |S_load| fell below " +
                       std::to_string(settings_.stop_ratio) + " x its peak " + std::to_string(peak);
          stop = true;
        }
        // Past the peak (the stress fell for a step while damage grew): switch to
        // dissipation control, its first increment the energy of the last step.
        if (!stop && !dissipation_ && settings_.dissipation_after_peak && r.n_damaged > 0 &&
            std::abs(r.S_load) < std::abs(before_last.S_load) && std::abs(r.S_load) < peak) {
          const double g = 0.5 * (before_last.S_load * (r.E_load - before_last.E_load) -
                                  before_last.E_load * (r.S_load - before_last.S_load));
          if (g > 0) {
            dissipation_ = true;
            tau0 = g;
            dis_tau_prev_ = g;
            tau_factor = 1;
            easy = 0;
            rows_.erase(std::remove(rows_.begin(), rows_.end(), e0_ + kd), rows_.end());
          }
        }
      }
      // The loop state after this step, complete before on_step() sees it (a
      // checkpoint written there restarts exactly here).
      progress_ = {step, si, eps_start, lambda, factor, easy, peak, dissipation_,
                   tau0, tau_factor, dis_tau_prev_, last, before_last};
      on_step(r);
      if (stop) return QuasiStaticOutcome::Stopped;
    }
    rows_ = all_rows;
    dissipation_ = false;
  }
  return QuasiStaticOutcome::Completed;
}

}  // namespace linkfem
