#include "analysis/homogenization.hpp"

#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "analysis/hardware_bound.hpp"
#include "analysis/homogenization_checks.hpp"
#include "analysis/homogenization_operators.hpp"
#include "analysis/love_weber.hpp"
#include "elements/particle_link.hpp"
#include "fem/affine_field.hpp"
#include "fem/assembler.hpp"
#include "fem/linear_solver.hpp"
#include "fem/nonfinite.hpp"
#include "util/error.hpp"
#include "util/memory_usage.hpp"
#include "util/linkfem_option.hpp"

namespace linkfem {

namespace {

/// The affine state of unit Voigt strain k (the control node at E = e_k, the
/// particles on the affine field of e_k): the start of load case k.
void affine_guess(const Model& m, int k, Vec x) {
  set_unit_vector(x, PetscInt(kDofsPerNode * m.control_node + k));
  add_affine_field(m, x, Vec6::Unit(k));
}

/// The right-hand side of load case k (E_k = 1, the other strains and the
/// pinned translations 0): b = −K e_k on the free rows, the prescribed values on
/// the others. xp is a work vector.
void load_case_rhs(HomogenizationOperators& ops, PetscInt e0, int k, Vec xp, Vec b) {
  set_unit_vector(xp, e0 + k);
  prescribed_rhs_from_product(ops.strain_coupling(k), xp, ops.constraints(), b);  // K xp = K e_k
}

/// "load case 4 (ε_yz = 1)", for messages.
std::string load_case_name(int k) {
  return "load case " + std::to_string(k + 1) + " (ε_" + voigt_name(k) + " = 1)";
}

/// Throws, naming the load case and the quantity, when a column of stresses
/// holds NaN or ±inf.
void check_stress_column(const Mat6& D, int k, const std::string& quantity) {
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(D(i, k)))
      throw std::runtime_error("homogenization: " + load_case_name(k) + ": the macroscopic stress σ_" + voigt_name(i) +
                               " from the " + quantity + " is " + value_word(D(i, k)));
}

}  // namespace

HomogenizationResult homogenize(const Model& model, const std::function<void(const std::string&)>& progress) {
  HomogenizationOperators ops(model, false);
  return homogenize(model, ops, progress);
}

HomogenizationResult homogenize(const Model& model, HomogenizationOperators& ops,
                                const std::function<void(const std::string&)>& progress) {
  // The options read first, so that a malformed value stops the run before its work.
  const bool count = read_option(opts::count_modes, model.n_nodes() * kDofsPerNode);
  const bool bound = read_option(opts::hardware_bound);
  HomogenizationResult res;
  auto tic = MPI_Wtime();
  const double t_begin = tic;
  auto lap = [&](const std::string& phase) {
    const double now = MPI_Wtime();
    res.timings[phase] += now - tic;
    tic = now;
  };
  auto report = [&](const std::string& what) {
    if (!progress) return;
    char buf[64];
    std::snprintf(buf, sizeof buf, " (%.2f s)", MPI_Wtime() - t_begin);
    progress(what + buf);
  };
  Assembler& asm_ = ops.assembler();
  Mat K = ops.assemble_stiffness();
  {
    MatInfo info;
    LF_PETSC(MatGetInfo(K, MAT_GLOBAL_SUM, &info));
    res.matrix_nonzeros = info.nz_used;
    res.matrix_mallocs = info.mallocs;
  }
  // A material's non-finite tangent would reach the solver as a failed
  // factorisation that does not say where it came from.
  if (const NonFiniteEntry bad = find_nonfinite(K); bad.found())
    throw std::runtime_error("homogenization: the stiffness matrix holds " + value_word(bad.value) + " in the row of " +
                             dof_description(model, bad.row, DofMeaning::Force) +
                             " (a link material returned a non-finite tangent)");
  lap("assembly");

  // Affine bound (21) and the analytic estimate's Σ A L, from this rank's links.
  Mat6 aff = Mat6::Zero();
  double sal = 0;
  for (const auto& l : model.links) {
    const auto& pl = l.element->link();
    aff += affine_contribution(pl.frame(), pl.area(), pl.length(), l.material->elastic_stiffness());
    sal += pl.area() * pl.length();
  }
  MPI_Allreduce(MPI_IN_PLACE, aff.data(), 36, MPI_DOUBLE, MPI_SUM, model.comm);
  MPI_Allreduce(MPI_IN_PLACE, &sal, 1, MPI_DOUBLE, MPI_SUM, model.comm);
  res.D_affine = aff / model.volume;
  res.sum_area_length = sal;
  {
    const Mat3 D0 = model.materials.begin()->second.material->elastic_stiffness();
    res.analytic = analytic_estimate(D0(0, 0), D0(1, 1), sal / model.volume);
  }

  // K_c (the particle block, strains and pinned translations prescribed), the
  // stabilised P and the KSP, made or refilled: analysis/homogenization_operators.hpp.
  ops.set_up_solver(&res.solver);  // frees K (analysis/homogenization_operators.hpp)
  K = nullptr;
  const Constraints& cons = ops.constraints();
  KSP ksp = ops.solver();
  lap("solver_setup");
  report("assembled and set up " + res.solver);

  const PetscInt e0 = PetscInt(kDofsPerNode * model.control_node);
  const double unit = ops.stiffness_unit();  // the operators are K / unit
  if (!std::isnormal(unit) || unit > 1e300) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "homogenization: the links' stiffness k·A/L is about %.3g, outside the range double precision "
                  "can solve with (1e-308 to 1e300): give k_N, k_S and the areas in other units",
                  unit);
    throw InputError(buf);
  }
  PetscVec xp = asm_.create_vector(), b = asm_.create_vector(), r = asm_.create_vector();
  PetscVec xs[6];  // the six solutions, for the energy form of D below
  for (int k = 0; k < 6; ++k) {
    Vec x = (xs[k] = asm_.create_vector());
    load_case_rhs(ops, e0, k, xp, b);
    // Start from the affine field u = H (x − x_pinned), φ = axial vector of the
    // skew part of H: it satisfies the constraints and (7), and leaves only the
    // fluctuations to the Krylov solver.
    affine_guess(model, k, x);
    res.iterations[k] = solve_or_throw(model, ksp, b, x, "homogenization: the linear solve of " + load_case_name(k));
    lap("solve");
    // Reactions on the E DOFs, the macroscopic stress × V (docs/model.md §2):
    // e_iᵀ K x = (K e_i)·x, K being symmetric.
    for (int i = 0; i < 6; ++i) {
      PetscScalar ri = 0;
      LF_PETSC(VecDot(ops.strain_coupling(i), x, &ri));
      res.D(i, k) = unit * ri / model.volume;
    }
    check_stress_column(res.D, k, "reactions");
    // Love–Weber: σ = (1/V) Σ F ⊗ l over all links.
    LoveWeberSum sum;
    NonFiniteLinkFinder bad_link(model);
    asm_.for_each_link(x, [&](const LinkState& ls) {
      sum.add(ls);
      bad_link.visit(ls);
    });
    if (const std::string bad = bad_link.describe(); !bad.empty())
      throw std::runtime_error("homogenization: " + load_case_name(k) + ": the link stress is not finite at " + bad);
    res.D_love_weber.col(k) = sum.stress(model.comm, model.volume);
    check_stress_column(res.D_love_weber, k, "Love–Weber average");
    lap("stress_recovery");
    report("load case " + std::to_string(k + 1) + "/6: " + std::to_string(res.iterations[k]) + " iterations");
  }

  // The reactions (K e_i)·x_k are linear in the solver's error δ_k: off by
  // −u_iᵀ K_ff δ_k. The energy form x_iᵀ K x_k is off by δ_iᵀ K_ff δ_k only,
  // because K x_k* vanishes on the free rows (equilibrium): it squares the
  // solver's relative error, so the tolerance can be the square root of the
  // accuracy wanted (linear_solver.hpp, kHomogenizationRtol). With ρ_k = b_k −
  // K_c x_k, the free rows' residual, x_iᵀ K x_k = (K e_i)·x_k − x_i·ρ_k
  // (ρ_k zeroed on the prescribed rows, where x_i holds E and the pins).
  for (int k = 0; k < 6; ++k) {
    load_case_rhs(ops, e0, k, xp, b);
    LF_PETSC(MatMult(ops.operator_matrix(), xs[k], r));
    LF_PETSC(VecAYPX(r, -1.0, b));
    zero_prescribed_rows(r, cons);
    for (int i = 0; i < 6; ++i) {
      PetscScalar xr = 0;
      LF_PETSC(VecDot(xs[i], r, &xr));
      res.D(i, k) -= unit * xr / model.volume;
    }
    check_stress_column(res.D, k, "energy form");
  }
  lap("stress_recovery");

  if (count) {
    // MUMPS scales rows before it pivots, so a component whose diagonal is
    // only rounding (the rotations when k_S = 0) would come out regular:
    // those rows are counted as the modes they are, and prescribed in the copy.
    PetscMat Kc = ops.constrained_copy();
    const std::vector<PetscInt> loose = rows_without_stiffness(model, Kc);
    long n_loose = long(loose.size());
    MPI_Allreduce(MPI_IN_PLACE, &n_loose, 1, MPI_LONG, MPI_SUM, model.comm);
    if (n_loose > 0) LF_PETSC(MatZeroRowsColumns(Kc, PetscInt(loose.size()), loose.data(), 1.0, nullptr, nullptr));
    res.zero_energy_modes = count_zero_energy_modes(Kc);
    if (res.zero_energy_modes >= 0) res.zero_energy_modes += n_loose;
    if (res.zero_energy_modes > 0) res.mechanism_particles = mechanism_particles(model, ksp, cons, 100);
    lap("mode_count");
  }
  // The run's peak memory: here, before the hardware bound's arrays could raise it.
  const PeakMemory mem = peak_memory(model.comm);
  res.memory = {{"peak_rss_max_rank", mem.max_rank_mb}, {"peak_rss_sum", mem.sum_mb}, {"ranks", mem.ranks}};

  // Against the machine's bandwidth, measured now (analysis/hardware_bound.hpp).
  if (bound) {
    Mat P;
    LF_PETSC(KSPGetOperators(ksp, nullptr, &P));
    double its = 0;
    for (int k : res.iterations) its += k;
    res.hardware = measure_hardware_bound(model, P, res.timings, its, res.matrix_nonzeros);
    lap("hardware_bound");
  }
  res.constants = elastic_constants(0.5 * (res.D + res.D.transpose()));
  res.love_weber_disagreement = love_weber_disagreement(res.D, res.D_love_weber);
  check_carries_load(res.D, res.D_affine);
  check_result(res, model.comm);
  return res;
}

}  // namespace linkfem
