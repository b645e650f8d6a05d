#include "analysis/homogenization_checks.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "fem/nonfinite.hpp"
#include "util/error.hpp"
#include "util/warnings.hpp"

namespace linkfem {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// "ε_xx" for a strain mode that is one component, else "0.707 ε_xx − 0.707 ε_yy".
std::string strain_words(const Vec6& v) {
  Vec6 u = v / v.cwiseAbs().maxCoeff();
  int big = 0;
  for (int i = 0; i < 6; ++i) big += std::abs(u[i]) > 1e-3;
  std::string s;
  for (int i = 0; i < 6; ++i) {
    if (std::abs(u[i]) <= 1e-3) continue;
    const std::string name = std::string("ε_") + voigt_name(i);
    if (big == 1) return name;
    if (!s.empty()) s += u[i] < 0 ? " − " : " + ";
    else if (u[i] < 0) s += "−";
    s += number(std::abs(u[i])) + " " + name;
  }
  return s;
}

/// "the strain 0.707 ε_xx − 0.707 ε_yy": a mechanism under a combination.
std::string load_words(const Vec6& v) { return "the strain " + strain_words(v); }

}  // namespace

double love_weber_disagreement(const Mat6& D, const Mat6& D_love_weber) {
  return (D - D_love_weber).stableNorm() / D.stableNorm();
}

void check_carries_load(const Mat6& D, const Mat6& D_affine) {
  const Mat6 S = 0.5 * (D + D.transpose());
  if (!S.allFinite() || !D_affine.allFinite()) return;  // check_result names what is not finite
  // The scale: the affine bound (21) is above D_e in the energy sense, and its
  // size is the links' own (k_N Σ A L / V), however small D_e is.
  Eigen::SelfAdjointEigenSolver<Mat6> bound(0.5 * (D_affine + D_affine.transpose()));
  const double scale = bound.eigenvalues().cwiseAbs().maxCoeff();
  const double tol = kSingularDe * scale;
  Eigen::SelfAdjointEigenSolver<Mat6> es(S);
  const auto& ev = es.eigenvalues();  // ascending
  if (ev[0] > tol) return;
  const char* why =
      ": the links do not span the periodic cell there (explicit Link records that leave it disconnected, or "
      "too few links through its faces) or form a mechanism; check the Link records, the interaction ratio or "
      "the cell";
  if (ev[5] <= tol)
    throw InputError("homogenization: the link network carries no load in any direction (D_e = 0 to " +
                     number(ev[5] / scale) + " of the affine bound)" + why);
  // Name the unit strains that meet no stiffness (D_kk ≈ 0); a mechanism under
  // a combination of them only is named by its eigenvector.
  static const char* axis[] = {"x", "y", "z"};
  std::string modes;
  for (int k = 0; k < 6; ++k)
    if (S(k, k) <= tol)
      modes += std::string(modes.empty() ? "" : ", ") +
               (k < 3 ? "direction " + std::string(axis[k]) + " (ε_" + voigt_name(k) + ")"
                      : "shear ε_" + std::string(voigt_name(k)));
  if (modes.empty()) modes = load_words(es.eigenvectors().col(0));
  int zeros = 0;
  for (int i = 0; i < 6; ++i) zeros += ev[i] <= tol;
  throw InputError("homogenization: the link network does not carry load in " + modes + " (D_e has " +
                   std::to_string(zeros) + " eigenvalue" + (zeros > 1 ? "s" : "") + " at or below " +
                   number(kSingularDe) + " of the affine bound)" + why);
}

void check_finite(const std::string& analysis, const std::string& name, const Mat6& D, const ElasticConstants& c) {
  auto finite = [&](const std::string& what, const auto& values) {
    for (Eigen::Index i = 0; i < values.size(); ++i)
      if (const double v = values.data()[i]; !std::isfinite(v))
        throw std::runtime_error(analysis + ": " + what + " holds " + value_word(v) + ": no result is written");
  };
  finite(name, D);
  finite("the compliance C_e of " + name, c.C);
  finite("E of " + name, c.E);
  finite("ν of " + name, c.nu);
  finite("G of " + name, c.G);
  finite("the average E, ν, G of " + name, Eigen::Vector3d(c.E_avg, c.nu_avg, c.G_t));
  finite("an anisotropy measure of " + name,
         Eigen::Vector4d(c.anisotropy.dE, c.anisotropy.dnu, c.anisotropy.dG, c.anisotropy.delta));
}

void check_result(const HomogenizationResult& r, MPI_Comm comm) {
  check_finite("homogenization", "D_e (from the reactions)", r.D, r.constants);
  check_finite("homogenization", "D_e (Love–Weber average)", r.D_love_weber, r.constants);  // (constants checked above)
  const double lw = r.love_weber_disagreement;
  if (!std::isfinite(lw))
    throw std::runtime_error("homogenization: the Love–Weber check is " + value_word(lw) + ": no result is written");
  if (lw > kLoveWeberRefuse)
    throw std::runtime_error("homogenization: the Love–Weber average of the link forces disagrees with the "
                             "reactions by " + number(lw) + " (relative; a converged solve agrees to ~1e-10): "
                             "the solution is not in equilibrium; tighten -ksp_rtol or check the solver");
  if (lw > kLoveWeberWarn)
    warn(comm, "homogenization: the Love–Weber average agrees with the reactions only to " + number(lw) +
                   " (a converged solve: ~1e-10); D_e is no more accurate than that");
}

}  // namespace linkfem
