#pragma once
/// A material point for unit tests: one link's committed and trial history,
/// driven by prescribed local strains the way the framework drives it
/// (every evaluation starts from committed; commit() accepts, discard() rolls back).
#include <vector>

#include "materials/link_material.hpp"

namespace linkfem::test {

class MaterialPoint {
 public:
  explicit MaterialPoint(const LinkMaterial& m, LinkInfo info = {1.0, 1.0})
      : m_(m), info_(info), committed_(m.history_size()), trial_(m.history_size()) {
    if (!committed_.empty()) m_.init_history(committed_.data());
    trial_ = committed_;
  }

  /// Evaluate at strain ε from the committed history; fills sigma(), tangent(), trial().
  bool evaluate(const Vec3& eps, TangentKind kind = TangentKind::Consistent) {
    return m_.evaluate(eps, committed_.data(), trial_.data(), info_, kind, sigma_, tangent_);
  }
  /// Evaluate then commit (one accepted step).
  Vec3 step(const Vec3& eps) {
    evaluate(eps);
    commit();
    return sigma_;
  }
  void commit() { committed_ = trial_; }
  void discard() { trial_ = committed_; }

  /// σ(ε) from the committed history, leaving this point's trial untouched.
  Vec3 stress_at(const Vec3& eps) const {
    std::vector<double> scratch(committed_.size());
    Vec3 s;
    Mat3 t;
    m_.evaluate(eps, committed_.data(), scratch.data(), info_, TangentKind::Elastic, s, t);
    return s;
  }
  /// Central finite-difference dσ/dε at ε with committed history fixed; column j = ∂σ/∂ε_j.
  Mat3 fd_tangent(const Vec3& eps, double h) const {
    Mat3 d;
    for (int j = 0; j < 3; ++j) {
      Vec3 ep = eps, em = eps;
      ep[j] += h;
      em[j] -= h;
      d.col(j) = (stress_at(ep) - stress_at(em)) / (2 * h);
    }
    return d;
  }
  /// One-sided (backward, −h) finite-difference dσ/dε_j column.
  Vec3 fd_column_backward(const Vec3& eps, int j, double h) const {
    Vec3 em = eps;
    em[j] -= h;
    return (stress_at(eps) - stress_at(em)) / h;
  }

  const Vec3& sigma() const { return sigma_; }
  const Mat3& tangent() const { return tangent_; }
  const std::vector<double>& committed() const { return committed_; }
  const std::vector<double>& trial() const { return trial_; }
  std::vector<double>& committed_mut() { return committed_; }

 private:
  const LinkMaterial& m_;
  LinkInfo info_;
  std::vector<double> committed_, trial_;
  Vec3 sigma_ = Vec3::Zero();
  Mat3 tangent_ = Mat3::Zero();
};

}  // namespace linkfem::test
