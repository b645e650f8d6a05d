// A plug-in material that throws a std::runtime_error where it is told to:
// in its constructor (throw_in ctor) or in evaluate() once the normal strain
// passes 1e-5 (throw_in evaluate), i.e. inside a quasi-static step. LinkFEM
// must report either in one message, naming the record and the plug-in.
#include <stdexcept>

#include "registry/plugin_api.hpp"

namespace {

using linkfem::Mat3;
using linkfem::Vec3;

class ThrowingLink : public linkfem::LinkMaterial {
 public:
  static linkfem::ParamSpec params() {
    linkfem::ParamSpec s;
    s.real("kn", "normal stiffness").required().positive();
    s.word("throw_in", {"ctor", "evaluate"}, "where to throw").required();
    return s;
  }
  explicit ThrowingLink(const linkfem::ParamValues& p) : kn_(p.real("kn")), in_evaluate_(p.string("throw_in") == "evaluate") {
    if (!in_evaluate_) throw std::runtime_error("cannot open my calibration table 'table.dat'");
  }
  Mat3 elastic_stiffness() const override { return Vec3(kn_, kn_, kn_).asDiagonal(); }
  bool evaluate(const Vec3& eps, const double*, double*, const linkfem::LinkInfo&, linkfem::TangentKind,
                Vec3& sigma, Mat3& tangent) const override {
    if (eps[0] > 1e-5) throw std::runtime_error("ThrowingLink: strain table ends at 1e-5");
    tangent = elastic_stiffness();
    sigma = tangent * eps;
    return true;
  }

 private:
  double kn_;
  bool in_evaluate_;
};

}  // namespace

LINKFEM_PLUGIN() {
  LINKFEM_PLUGIN_MATERIAL(ThrowingLink, "ThrowingLink");
}
