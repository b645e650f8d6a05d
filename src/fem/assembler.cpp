#include "fem/assembler.hpp"

#include <algorithm>
#include <stdexcept>

#include "elements/particle_link.hpp"

namespace linkfem {

Assembler::Assembler(const Model& model, HistoryStore& history) : model_(model), history_(history) {
  const Index begin = model.owned_begin(), end = model.owned_end();
  for (const auto& l : model.links) {
    const auto nodes = l.element->nodes();
    for (int a = 0; a < l.element->num_nodes(); ++a)
      if (nodes[a] < begin || nodes[a] >= end) ghost_nodes_.push_back(nodes[a]);
  }
  std::sort(ghost_nodes_.begin(), ghost_nodes_.end());
  ghost_nodes_.erase(std::unique(ghost_nodes_.begin(), ghost_nodes_.end()), ghost_nodes_.end());
  const Index n_owned = end - begin;
  local_block_.reserve(model.links.size());
  for (const auto& l : model.links) {
    const auto nodes = l.element->nodes();
    std::array<Index, 3> blk{-1, -1, -1};
    for (int a = 0; a < l.element->num_nodes(); ++a) {
      if (nodes[a] >= begin && nodes[a] < end) blk[a] = nodes[a] - begin;
      else blk[a] = n_owned + (std::lower_bound(ghost_nodes_.begin(), ghost_nodes_.end(), nodes[a]) -
                               ghost_nodes_.begin());
    }
    local_block_.push_back(blk);
  }
  std::vector<PetscInt> ghosts(ghost_nodes_.begin(), ghost_nodes_.end());
  LF_PETSC(VecCreateGhostBlock(model.comm, kDofsPerNode, kDofsPerNode * n_owned, PETSC_DECIDE,
                               static_cast<PetscInt>(ghosts.size()), ghosts.data(), ghosted_.out()));
}

PetscVec Assembler::create_vector() const {
  PetscVec v;
  const Index n_owned = model_.owned_end() - model_.owned_begin();
  LF_PETSC(VecCreate(model_.comm, v.out()));
  LF_PETSC(VecSetSizes(v, kDofsPerNode * n_owned, kDofsPerNode * model_.n_nodes()));
  LF_PETSC(VecSetBlockSize(v, kDofsPerNode));
  LF_PETSC(VecSetFromOptions(v));
  return v;
}

/// Number of leading element nodes whose blocks go into a matrix of this coupling
/// (the control node, when present, is always the last element node).
static int matrix_nodes(const LinkElement& e, Coupling coupling) {
  return coupling == Coupling::Full ? e.num_nodes() : std::min(e.num_nodes(), 2);
}

PetscMat Assembler::create_matrix(Coupling coupling) const {
  const PetscInt n_local = kDofsPerNode * (model_.owned_end() - model_.owned_begin());
  const PetscInt n_global = kDofsPerNode * model_.n_nodes();
  auto make = [&](PetscMat& m) {
    LF_PETSC(MatCreate(model_.comm, m.out()));
    LF_PETSC(MatSetSizes(m, n_local, n_local, n_global, n_global));
    LF_PETSC(MatSetBlockSize(m, kDofsPerNode));
  };
  PetscMat pre, K;
  make(pre);
  LF_PETSC(MatSetType(pre, MATPREALLOCATOR));
  LF_PETSC(MatSetUp(pre));
  const std::vector<PetscScalar> zeros(kMaxElementDofs * kMaxElementDofs, 0.0);
  // Every node couples to itself (diagonal block present even for an isolated node).
  for (Index n = model_.owned_begin(); n < model_.owned_end(); ++n) {
    const PetscInt b = static_cast<PetscInt>(n);
    LF_PETSC(MatSetValuesBlocked(pre, 1, &b, 1, &b, zeros.data(), INSERT_VALUES));
  }
  for (const auto& l : model_.links) {
    const auto nodes = l.element->nodes();
    const PetscInt idx[3] = {PetscInt(nodes[0]), PetscInt(nodes[1]), PetscInt(nodes[2])};
    const int nn = matrix_nodes(*l.element, coupling);
    LF_PETSC(MatSetValuesBlocked(pre, nn, idx, nn, idx, zeros.data(), INSERT_VALUES));
  }
  LF_PETSC(MatAssemblyBegin(pre, MAT_FINAL_ASSEMBLY));
  LF_PETSC(MatAssemblyEnd(pre, MAT_FINAL_ASSEMBLY));
  make(K);
  LF_PETSC(MatSetType(K, MATAIJ));
  LF_PETSC(MatSetFromOptions(K));
  LF_PETSC(MatPreallocatorPreallocate(pre, PETSC_TRUE, K));
  LF_PETSC(MatSetOption(K, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  LF_PETSC(MatSetOption(K, MAT_SYMMETRIC, PETSC_TRUE));
  LF_PETSC(MatSetOption(K, MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
  return K;
}

Assembler::~Assembler() {
  if (coo_matrix_) MatDestroy(&coo_matrix_);
}

template <class Add>
void Assembler::for_each_entry(Coupling coupling, Add&& add) const {
  for (Index n = model_.owned_begin(); n < model_.owned_end(); ++n)
    for (int r = 0; r < kDofsPerNode; ++r)
      for (int c = 0; c < kDofsPerNode; ++c) add(kDofsPerNode * n + r, kDofsPerNode * n + c);
  for (const auto& l : model_.links) {
    const auto nodes = l.element->nodes();
    const int m = kDofsPerNode * matrix_nodes(*l.element, coupling);
    for (int r = 0; r < m; ++r)
      for (int c = 0; c < m; ++c)
        add(kDofsPerNode * nodes[r / kDofsPerNode] + r % kDofsPerNode,
            kDofsPerNode * nodes[c / kDofsPerNode] + c % kDofsPerNode);
  }
}

PetscMat Assembler::create_reassembled_matrix(Coupling coupling) {
  if (coo_matrix_) throw std::logic_error("Assembler: one reassembled matrix per assembler");
  PetscMat K = create_matrix(coupling);
  std::vector<PetscInt> rows, cols;
  for_each_entry(coupling, [&](Index r, Index c) {
    rows.push_back(PetscInt(r));
    cols.push_back(PetscInt(c));
  });
  LF_PETSC(MatSetPreallocationCOO(K, PetscCount(rows.size()), rows.data(), cols.data()));
  coo_values_.assign(rows.size(), 0.0);
  coo_coupling_ = coupling;
  coo_matrix_ = K;
  LF_PETSC(PetscObjectReference(reinterpret_cast<PetscObject>(coo_matrix_)));
  return K;
}

void Assembler::gather(Vec u) {
  LF_PETSC(VecCopy(u, ghosted_));
  LF_PETSC(VecGhostUpdateBegin(ghosted_, INSERT_VALUES, SCATTER_FORWARD));
  LF_PETSC(VecGhostUpdateEnd(ghosted_, INSERT_VALUES, SCATTER_FORWARD));
}

ElemVec Assembler::element_dofs(size_t e) const {
  const int nn = model_.links[e].element->num_nodes();
  ElemVec d(kDofsPerNode * nn);
  for (int a = 0; a < nn; ++a)
    for (int c = 0; c < kDofsPerNode; ++c) d[kDofsPerNode * a + c] = local_[kDofsPerNode * local_block_[e][a] + c];
  return d;
}

namespace {

/// ke ← Tᵀ ke T with T = blockdiag(I₁₂, R): the control node's rows and columns.
void apply_control_map(ElemMat& ke, const Eigen::Matrix<double, 6, 6>& R) {
  ke.topRightCorner<12, 6>() = (ke.topRightCorner<12, 6>() * R).eval();
  ke.bottomLeftCorner<6, 12>() = (R.transpose() * ke.bottomLeftCorner<6, 12>()).eval();
  ke.bottomRightCorner<6, 6>() = (R.transpose() * ke.bottomRightCorner<6, 6>() * R).eval();
}

bool evaluate(const ModelLink& l, const Evaluation& how, const Vec3& eps, const HistoryStore& h, size_t e,
              double* trial, Vec3& sigma, Mat3& D) {
  return how.extrapolated
             ? l.material->evaluate_extrapolated(eps, h.committed(e), h.previous(e), how.ratio, trial,
                                                 l.element->link().info(), sigma, D)
             : l.material->evaluate(eps, h.committed(e), trial, l.element->link().info(), how.tangent, sigma, D);
}

}  // namespace

void Assembler::for_each_link(Vec u, const Evaluation& how, const std::function<void(const LinkState&)>& visit) {
  gather(u);
  Vec lf;
  LF_PETSC(VecGhostGetLocalForm(ghosted_, &lf));
  LF_PETSC(VecGetArrayRead(lf, &local_));
  for (size_t e = 0; e < model_.links.size(); ++e) {
    const auto& l = model_.links[e];
    const Vec3 eps = l.element->strain(element_dofs(e));
    Vec3 sigma;
    Mat3 D;
    evaluate(l, how, eps, history_, e, history_.trial(e), sigma, D);
    visit({&l, e, eps, sigma});
  }
  LF_PETSC(VecRestoreArrayRead(lf, &local_));
  LF_PETSC(VecGhostRestoreLocalForm(ghosted_, &lf));
  local_ = nullptr;
}

bool Assembler::assemble(Vec u, Vec f_int, Mat K, const Evaluation& how, Coupling coupling) {
  gather(u);
  Vec lf;
  LF_PETSC(VecGhostGetLocalForm(ghosted_, &lf));
  LF_PETSC(VecGetArrayRead(lf, &local_));
  if (f_int) LF_PETSC(VecZeroEntries(f_int));
  const bool coo = K && K == coo_matrix_;
  if (coo && coupling != coo_coupling_) throw std::logic_error("Assembler: the reassembled matrix has another coupling");
  if (K && !coo) LF_PETSC(MatZeroEntries(K));
  // Coordinate order (for_each_entry): the owned nodes' diagonal blocks (zero
  // here, present for isolated nodes), then the element matrices.
  size_t at = size_t(kDofsPerNode * kDofsPerNode) * size_t(model_.owned_end() - model_.owned_begin());
  if (coo) std::fill(coo_values_.begin(), coo_values_.begin() + long(at), 0.0);
  int ok = 1;
  for (size_t e = 0; e < model_.links.size(); ++e) {
    const auto& l = model_.links[e];
    const int nn = l.element->num_nodes();
    const auto nodes = l.element->nodes();
    const PetscInt idx[3] = {PetscInt(nodes[0]), PetscInt(nodes[1]), PetscInt(nodes[2])};
    const Vec3 eps = l.element->strain(element_dofs(e));
    Vec3 sigma;
    Mat3 D;
    if (!evaluate(l, how, eps, history_, e, history_.trial(e), sigma, D)) ok = 0;
    if (f_int) {
      const ElemVec f = l.element->force(sigma);
      LF_PETSC(VecSetValuesBlocked(f_int, nn, idx, f.data(), ADD_VALUES));
    }
    if (coo) {
      ElemMat ke = l.element->stiffness(D);
      const int m = kDofsPerNode * matrix_nodes(*l.element, coupling);
      if (m == 18 && !control_map_.isIdentity(0)) apply_control_map(ke, control_map_);
      for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c) coo_values_[at++] = ke(r, c);
    } else if (K) {
      const ElemMat ke = l.element->stiffness(D);
      const int nm = matrix_nodes(*l.element, coupling);
      if (nm == nn) {
        LF_PETSC(MatSetValuesBlocked(K, nn, idx, nn, idx, ke.data(), ADD_VALUES));
      } else {  // the leading particle block, row-major
        const int m = kDofsPerNode * nm;
        const ElemMat kp = ke.topLeftCorner(m, m);
        LF_PETSC(MatSetValuesBlocked(K, nm, idx, nm, idx, kp.data(), ADD_VALUES));
      }
    }
  }
  LF_PETSC(VecRestoreArrayRead(lf, &local_));
  LF_PETSC(VecGhostRestoreLocalForm(ghosted_, &lf));
  local_ = nullptr;
  if (f_int) {
    LF_PETSC(VecAssemblyBegin(f_int));
    LF_PETSC(VecAssemblyEnd(f_int));
  }
  if (coo) {
    LF_PETSC(MatSetValuesCOO(K, coo_values_.data(), INSERT_VALUES));
  } else if (K) {
    LF_PETSC(MatAssemblyBegin(K, MAT_FINAL_ASSEMBLY));
    LF_PETSC(MatAssemblyEnd(K, MAT_FINAL_ASSEMBLY));
  }
  int all_ok = 0;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, model_.comm);
  return all_ok == 1;
}

}  // namespace linkfem
