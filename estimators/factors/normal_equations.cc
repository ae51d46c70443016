#include "estimators/factors/normal_equations.h"

#include <algorithm>
#include <unordered_map>

#include "estimators/factors/pose_manifold.h"
#include "estimators/factors/schur_complement.h"

namespace viomc::estimators::factors {

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// One eliminated variable's accumulated blocks: H_ee, b_e and the couplings H_ed.
struct EliminatedBlock {
  Eigen::MatrixXd H;
  Eigen::VectorXd b;
  std::vector<std::pair<int, Eigen::MatrixXd>> couplings;  ///< dense variable index, H_ed

  Eigen::MatrixXd& Coupling(int dense_index, int rows, int cols) {
    for (auto& c : couplings) {
      if (c.first == dense_index) return c.second;
    }
    couplings.emplace_back(dense_index, Eigen::MatrixXd::Zero(rows, cols));
    return couplings.back().second;
  }
};

/// out += w A^T B for column-major A (m x a) and B (m x b) and a column-major block `out` with
/// outer stride `stride`: fixed-size code for the smoother's factors (m = 2 pixel residuals,
/// m = 15 IMU, m = 3 a landmark's elimination; blocks of 3, 6 or 9, or b = 1 for a gradient),
/// dynamic otherwise.
template <int M, int A, int B>
void AddWeightedProductFixed(const double* a, const double* b, double w, double* out,
                             Eigen::Index stride) {
  const Eigen::Map<const Eigen::Matrix<double, M, A>> Ja(a);
  const Eigen::Map<const Eigen::Matrix<double, M, B>> Jb(b);
  Eigen::Map<Eigen::Matrix<double, A, B>, 0, Eigen::OuterStride<>> O(out,
                                                                     Eigen::OuterStride<>(stride));
  O.noalias() += w * (Ja.transpose() * Jb);
}

template <int M, int A>
bool AddWeightedProductB(int nb, const double* a, const double* b, double w, double* out,
                         Eigen::Index stride) {
  switch (nb) {
    case 1:
      AddWeightedProductFixed<M, A, 1>(a, b, w, out, stride);
      return true;
    case 3:
      AddWeightedProductFixed<M, A, 3>(a, b, w, out, stride);
      return true;
    case 6:
      AddWeightedProductFixed<M, A, 6>(a, b, w, out, stride);
      return true;
    case 9:
      AddWeightedProductFixed<M, A, 9>(a, b, w, out, stride);
      return true;
    default:
      return false;
  }
}

template <int M>
bool AddWeightedProductA(int na, int nb, const double* a, const double* b, double w, double* out,
                         Eigen::Index stride) {
  switch (na) {
    case 3:
      return AddWeightedProductB<M, 3>(nb, a, b, w, out, stride);
    case 6:
      return AddWeightedProductB<M, 6>(nb, a, b, w, out, stride);
    case 9:
      return AddWeightedProductB<M, 9>(nb, a, b, w, out, stride);
    default:
      return false;
  }
}

void AddWeightedProduct(int m, int na, int nb, const double* a, const double* b, double w,
                        double* out, Eigen::Index stride) {
  bool done = false;
  switch (m) {
    case 2:
      done = AddWeightedProductA<2>(na, nb, a, b, w, out, stride);
      break;
    case 3:
      done = AddWeightedProductA<3>(na, nb, a, b, w, out, stride);
      break;
    case 15:
      done = AddWeightedProductA<15>(na, nb, a, b, w, out, stride);
      break;
    default:
      break;
  }
  if (done) return;
  const Eigen::Map<const Eigen::MatrixXd> Ja(a, m, na), Jb(b, m, nb);
  Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> O(out, na, nb, Eigen::OuterStride<>(stride));
  O.noalias() += w * (Ja.transpose() * Jb);
}

/// The tangent Jacobian (column-major m x 6) of an ambient pose Jacobian (row-major m x 7).
void PoseTangentJacobian(int m, const double* ambient, const double* pose, double* tangent) {
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus;
  PoseManifold().PlusJacobian(pose, plus.data());
  if (m == 2) {
    Eigen::Map<Eigen::Matrix<double, 2, 6>>(tangent).noalias() =
        Eigen::Map<const Eigen::Matrix<double, 2, 7, Eigen::RowMajor>>(ambient) * plus;
  } else if (m == 15) {
    Eigen::Map<Eigen::Matrix<double, 15, 6>>(tangent).noalias() =
        Eigen::Map<const Eigen::Matrix<double, 15, 7, Eigen::RowMajor>>(ambient) * plus;
  } else {
    Eigen::Map<Eigen::MatrixXd>(tangent, m, 6).noalias() =
        Eigen::Map<const RowMajor>(ambient, m, 7) * plus;
  }
}

/// Whether a factor is accumulated by one product (BuildNormalEquations): every block it reads
/// is dense and there are more than the default smoother's prior can read (two blocks for each
/// of at most K - 1 = 9 kept states, and a margin), so that the default's products, and with
/// them its bits, stay as they were.
bool AllDenseAndMany(const std::vector<int>& where) {
  constexpr size_t kManyBlocks = 24;
  if (where.size() <= kManyBlocks) return false;
  return std::all_of(where.begin(), where.end(), [](int w) { return w > 0; });
}

}  // namespace

bool BuildNormalEquations(const std::vector<FactorRef>& factors, const std::vector<Variable>& dense,
                          const std::vector<Variable>& eliminated, NormalEquations* out) {
  std::unordered_map<const double*, int> dense_index, elim_index;
  out->variables = dense;
  out->offsets.clear();
  int dim = 0;
  for (size_t i = 0; i < dense.size(); ++i) {
    dense_index[dense[i].values] = static_cast<int>(i);
    out->offsets.push_back(dim);
    dim += dense[i].TangentSize();
  }
  for (size_t i = 0; i < eliminated.size(); ++i)
    elim_index[eliminated[i].values] = static_cast<int>(i);
  // Only the upper block triangle of H is accumulated (block (i, j) with offset i <= offset j);
  // the lower one is its mirror, set at the end.
  out->H = Eigen::MatrixXd::Zero(dim, dim);
  out->b = Eigen::VectorXd::Zero(dim);
  std::vector<EliminatedBlock> elim(eliminated.size());
  for (size_t i = 0; i < eliminated.size(); ++i) {
    const int t = eliminated[i].TangentSize();
    elim[i].H = Eigen::MatrixXd::Zero(t, t);
    elim[i].b = Eigen::VectorXd::Zero(t);
  }

  // Workspaces reused by every factor: the ambient Jacobians (row-major, Ceres' layout), the
  // tangent ones (column-major) and the residual.
  std::vector<double> ambient, tangent, residual;
  std::vector<double*> jacobian_ptrs;
  std::vector<int> where, tangent_offset;
  std::vector<const Variable*> var;
  Eigen::MatrixXd whole;  // a many-block factor's J^T W J (upper triangle)
  using ColMap = Eigen::Map<Eigen::MatrixXd>;
  for (const FactorRef& f : factors) {
    const int m = f.cost->num_residuals();
    const auto& sizes = f.cost->parameter_block_sizes();
    const size_t n = f.blocks.size();
    jacobian_ptrs.assign(n, nullptr);
    // Where each block goes: +1 + index for dense, -1 - index for eliminated, 0 for fixed.
    where.assign(n, 0);
    var.assign(n, nullptr);
    tangent_offset.assign(n, 0);
    size_t ambient_size = 0, tangent_size = 0;
    for (size_t k = 0; k < n; ++k) {
      if (auto it = dense_index.find(f.blocks[k]); it != dense_index.end()) {
        where[k] = 1 + it->second;
        var[k] = &dense[it->second];
      } else if (auto e = elim_index.find(f.blocks[k]); e != elim_index.end()) {
        where[k] = -1 - e->second;
        var[k] = &eliminated[e->second];
      } else {
        continue;
      }
      ambient_size += static_cast<size_t>(m) * sizes[k];
      tangent_offset[k] = static_cast<int>(tangent_size);
      tangent_size += static_cast<size_t>(m) * var[k]->TangentSize();
    }
    if (ambient.size() < ambient_size) ambient.resize(ambient_size);
    if (tangent.size() < tangent_size) tangent.resize(tangent_size);
    if (residual.size() < static_cast<size_t>(m)) residual.resize(m);
    size_t offset = 0;
    for (size_t k = 0; k < n; ++k) {
      if (!where[k]) continue;
      jacobian_ptrs[k] = ambient.data() + offset;
      offset += static_cast<size_t>(m) * sizes[k];
    }
    Eigen::Map<Eigen::VectorXd> r(residual.data(), m);
    if (!f.cost->Evaluate(f.blocks.data(), r.data(), jacobian_ptrs.data())) return false;
    double weight = 1.0;
    if (f.loss) {
      double rho[3];
      f.loss->Evaluate(r.squaredNorm(), rho);
      weight = std::max(rho[1], 0.0);
    }
    if (weight == 0.0) continue;
    for (size_t k = 0; k < n; ++k) {
      if (!where[k]) continue;
      double* T = tangent.data() + tangent_offset[k];
      if (var[k]->is_pose) {
        PoseTangentJacobian(m, jacobian_ptrs[k], f.blocks[k], T);
      } else {
        ColMap(T, m, sizes[k]) = Eigen::Map<const RowMajor>(jacobian_ptrs[k], m, sizes[k]);
      }
    }
    if (AllDenseAndMany(where)) {
      // One product for the whole factor (the prior with landmarks in it: ~100 blocks of 3
      // and a few hundred rows), then scattered: the per-pair products below would make
      // n^2 / 2 small dynamic-size products of m rows each, the same flops at a fraction of
      // the speed (session 8: 25 % of a landmarks-in-prior trial's CPU went there).
      const Eigen::Index cols = static_cast<Eigen::Index>(tangent_size) / m;
      const Eigen::Map<const Eigen::MatrixXd> T(tangent.data(), m, cols);
      whole.setZero(cols, cols);
      whole.selfadjointView<Eigen::Upper>().rankUpdate(T.transpose(), weight);
      const Eigen::VectorXd g = weight * (T.transpose() * r);
      for (size_t k = 0; k < n; ++k) {
        const int tk = var[k]->TangentSize(), ok = out->offsets[where[k] - 1];
        const int ck = tangent_offset[k] / m;
        out->b.segment(ok, tk) += g.segment(ck, tk);
        for (size_t l = 0; l < n; ++l) {
          const int tl = var[l]->TangentSize(), ol = out->offsets[where[l] - 1];
          if (ol < ok) continue;
          const int cl = tangent_offset[l] / m;
          // `whole` holds its upper triangle: block (ck, cl) there, or the mirror of (cl, ck).
          if (cl >= ck) {
            out->H.block(ok, ol, tk, tl) += whole.block(ck, cl, tk, tl);
          } else {
            out->H.block(ok, ol, tk, tl) += whole.block(cl, ck, tl, tk).transpose();
          }
        }
      }
      continue;
    }
    for (size_t k = 0; k < n; ++k) {
      if (!where[k]) continue;
      const int tk = var[k]->TangentSize();
      const double* T_k = tangent.data() + tangent_offset[k];
      if (where[k] > 0) {
        const int ok = out->offsets[where[k] - 1];
        AddWeightedProduct(m, tk, 1, T_k, r.data(), weight, out->b.data() + ok, dim);
        for (size_t l = 0; l < n; ++l) {
          if (where[l] <= 0) continue;
          const int ol = out->offsets[where[l] - 1];
          if (ol < ok) continue;  // the lower triangle: its mirror (l, k) is accumulated
          AddWeightedProduct(m, tk, var[l]->TangentSize(), T_k, tangent.data() + tangent_offset[l],
                             weight, &out->H(ok, ol), dim);
        }
      } else {
        EliminatedBlock& e = elim[-1 - where[k]];
        AddWeightedProduct(m, tk, 1, T_k, r.data(), weight, e.b.data(), tk);
        for (size_t l = 0; l < n; ++l) {
          if (!where[l]) continue;
          const int tl = var[l]->TangentSize();
          const double* T_l = tangent.data() + tangent_offset[l];
          if (where[l] == where[k]) {
            AddWeightedProduct(m, tk, tl, T_k, T_l, weight, e.H.data(), tk);
          } else if (where[l] > 0) {
            AddWeightedProduct(m, tk, tl, T_k, T_l, weight, e.Coupling(where[l] - 1, tk, tl).data(),
                               tk);
          }
        }
      }
    }
  }

  // H_ij -= H_ie H_ee^+ H_ej = H_ei^T G_j with G_j = H_ee^+ H_ej, and b_i -= H_ei^T H_ee^+ b_e.
  std::vector<Eigen::MatrixXd> G;
  for (EliminatedBlock& e : elim) {
    if (e.couplings.empty()) continue;
    const int te = static_cast<int>(e.H.rows());
    const Eigen::MatrixXd H_inv =
        te == 3 ? Eigen::MatrixXd(ScaledPseudoInverse3(e.H)) : ScaledPseudoInverse(e.H);
    const Eigen::VectorXd g_b = H_inv * e.b;
    G.resize(e.couplings.size());
    for (size_t j = 0; j < e.couplings.size(); ++j) G[j].noalias() = H_inv * e.couplings[j].second;
    for (size_t i = 0; i < e.couplings.size(); ++i) {
      const auto& [vi, H_ei] = e.couplings[i];
      const int oi = out->offsets[vi], ti = static_cast<int>(H_ei.cols());
      AddWeightedProduct(te, ti, 1, H_ei.data(), g_b.data(), -1.0, out->b.data() + oi, dim);
      for (size_t j = 0; j < e.couplings.size(); ++j) {
        const int oj = out->offsets[e.couplings[j].first];
        if (oj < oi) continue;
        AddWeightedProduct(te, ti, static_cast<int>(G[j].cols()), H_ei.data(), G[j].data(), -1.0,
                           &out->H(oi, oj), dim);
      }
    }
  }
  for (int j = 0; j < dim; ++j) {
    for (int i = j + 1; i < dim; ++i) out->H(i, j) = out->H(j, i);
  }
  return true;
}

}  // namespace viomc::estimators::factors
