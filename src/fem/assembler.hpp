#pragma once
/// Assembly of the global internal force and tangent into PETSc parallel objects
/// (block size 6: one block per node). Each rank assembles its own links; values
/// for rows of other ranks travel through PETSc's stash. The matrix is
/// preallocated exactly (MATPREALLOCATOR) from the link pattern.
#include <functional>
#include <vector>

#include "fem/history.hpp"
#include "fem/petsc_handles.hpp"
#include "model/model.hpp"

namespace linkfem {

/// Link state at a solution, as seen by the analyses and outputs.
struct LinkState {
  const ModelLink* link;
  size_t index;  ///< index in Model::links
  Vec3 strain;   ///< ε (4), local frame
  Vec3 stress;   ///< σ, local frame
};

/// Which node couplings a matrix holds. ParticlesOnly leaves out the blocks that
/// couple particles to the control node (the macro strains): the right matrix
/// to precondition with when all six strains are prescribed, and free of the
/// dense row and column that would make AMG coarse grids dense.
enum class Coupling { Full, ParticlesOnly };

/// How the link materials are evaluated: implicitly (LinkMaterial::evaluate
/// with this tangent), or by IMPL-EX (LinkMaterial::evaluate_extrapolated with
/// this ratio of step sizes; the tangent is then the extrapolated one). Either
/// way the trial history receives the implicit update.
struct Evaluation {
  TangentKind tangent = TangentKind::Consistent;
  bool extrapolated = false;
  double ratio = 0;
  static Evaluation implicit(TangentKind t) { return {t, false, 0}; }
  static Evaluation implex(double ratio) { return {TangentKind::Consistent, true, ratio}; }
};

class Assembler {
 public:
  Assembler(const Model& model, HistoryStore& history);

  const Model& model() const { return model_; }
  /// A global vector with the DOF layout (6 per node, rank-contiguous).
  PetscVec create_vector() const;
  /// The tangent matrix, preallocated exactly; type AIJ unless -mat_type says otherwise.
  PetscMat create_matrix(Coupling coupling = Coupling::Full) const;
  /// The same for a matrix assembled again and again (Newton iterations): its
  /// entries are given in coordinate form once (MatSetPreallocationCOO), each
  /// assembly then writes the element values in that order, with no search of
  /// the sparsity pattern (about 8 bytes per element-matrix entry kept). One
  /// such matrix per assembler; assemble() recognises it.
  PetscMat create_reassembled_matrix(Coupling coupling = Coupling::Full);
  /// The reassembled matrix then receives Mᵀ K M, M = blockdiag(I, …, I, R)
  /// with R acting on the control node's six DOFs (the load frame of the
  /// quasi-static analysis: unknowns ε′ with E = R ε′); R = I at the start.
  void set_control_map(const Eigen::Matrix<double, 6, 6>& R) { control_map_ = R; }

  /// f_int(u) and/or K(u) (either may be null). Material evaluations read the
  /// committed history and write the trial one. Returns false if a material
  /// reported an inadmissible state (on any rank).
  bool assemble(Vec u, Vec f_int, Mat K, const Evaluation& how, Coupling coupling = Coupling::Full);
  bool assemble(Vec u, Vec f_int, Mat K, TangentKind kind, Coupling coupling = Coupling::Full) {
    return assemble(u, f_int, K, Evaluation::implicit(kind), coupling);
  }

  /// Visit this rank's links at solution u with the stress of `how` (the
  /// implicit one by default); trial history is written as in assemble().
  void for_each_link(Vec u, const std::function<void(const LinkState&)>& visit) {
    for_each_link(u, Evaluation::implicit(TangentKind::Elastic), visit);
  }
  void for_each_link(Vec u, const Evaluation& how, const std::function<void(const LinkState&)>& visit);

 private:
  void gather(Vec u);  // u → ghosted local copy
  ElemVec element_dofs(size_t link) const;
  /// Visit the entries a matrix of this coupling receives, in assembly order:
  /// the diagonal block of every owned node, then each link's element matrix
  /// (row-major); add(row, col) with global point indices.
  template <class Add>
  void for_each_entry(Coupling coupling, Add&& add) const;

  const Model& model_;
  HistoryStore& history_;
  PetscVec ghosted_;
  std::vector<Index> ghost_nodes_;
  std::vector<std::array<Index, 3>> local_block_;  // per link: block of each node in the local form
  const PetscScalar* local_ = nullptr;
  PetscVec local_form_;
  // The matrix of create_reassembled_matrix() (a reference held), its
  // coupling, and the buffer of its values in coordinate order.
  Mat coo_matrix_ = nullptr;
  Coupling coo_coupling_ = Coupling::Full;
  std::vector<PetscScalar> coo_values_;
  Eigen::Matrix<double, 6, 6> control_map_ = Eigen::Matrix<double, 6, 6>::Identity();

 public:
  ~Assembler();
  Assembler(const Assembler&) = delete;
  Assembler& operator=(const Assembler&) = delete;
};

}  // namespace linkfem
