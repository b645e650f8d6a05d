#pragma once
/// A read-only view of a committed solution, all that the writers (steps.csv,
/// results.h5, VTK) may see of it: the model, this rank's rows of the
/// displacement vector, the committed history and each link's strain and
/// stress. The writers read damage, inelastic strain and "broken" through the
/// material's queries (LinkMaterial::damage, …), never by history names.
#include <span>
#include <vector>

#include "elements/particle_link.hpp"
#include "fem/history.hpp"
#include "model/model.hpp"

namespace linkfem {

/// Strain ε = u_c / L (4) and stress σ of one link, local frame {N, S1, S2}.
struct LinkResult {
  Vec3 strain = Vec3::Zero();
  Vec3 stress = Vec3::Zero();
};

struct SolutionView {
  const Model& model;
  /// u = M x: 6 per owned node of this rank, in node order (translations,
  /// rotations; the control node, when this rank owns it, last: the global E).
  std::span<const double> u;
  const HistoryStore& history;  ///< committed (and the step before: previous())
  /// This rank's links, in Model::links order.
  std::span<const LinkResult> links;

  /// ω, ε_in and "broken" of link l from its committed history.
  double damage(size_t l) const { return model.links[l].material->damage(history.committed(l)); }
  Vec3 inelastic_strain(size_t l) const {
    return model.links[l].material->inelastic_strain(history.committed(l));
  }
  bool broken(size_t l) const { return model.links[l].material->broken(history.committed(l)); }
  /// The displacement jump at the facet u_c = L ε (4): its normal part (the
  /// crack opening, negative in contact) and the length of its tangential part.
  double opening(size_t l) const { return model.links[l].element->link().length() * links[l].strain[0]; }
  double sliding(size_t l) const {
    return model.links[l].element->link().length() * links[l].strain.tail<2>().norm();
  }
};

}  // namespace linkfem
