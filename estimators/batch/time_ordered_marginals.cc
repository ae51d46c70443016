#include "estimators/batch/time_ordered_marginals.h"

#include <Eigen/Cholesky>
#include <algorithm>

namespace viomc::estimators::batch {

namespace {

using Eigen::MatrixXd;

/// One block column of L (file comment): the eliminated variable, its diagonal factor and its
/// rows below, over the listed variables in order.
struct Column {
  int key = 0;
  MatrixXd L_vv;
  std::vector<int> rows;  ///< keys of S
  MatrixXd L_Sv;
};

/// A symmetric matrix over a changing set of variables, stored in the lower triangle of a dense
/// array; removed variables leave zero rows until Compact().
class LiveMatrix {
 public:
  explicit LiveMatrix(const std::vector<int>& dims) : dims_(dims), offset_(dims.size(), -1) {}

  int Used() const { return used_; }
  int Offset(int key) const { return offset_[key]; }
  int Dim(int key) const { return dims_[key]; }
  const std::vector<int>& Live() const { return live_; }
  bool IsLive(int key) const { return offset_[key] >= 0; }

  void Add(int key) {
    const int d = dims_[key];
    if (used_ + d > A_.rows()) {
      const int capacity = std::max(2 * static_cast<int>(A_.rows()), used_ + d + 64);
      MatrixXd grown = MatrixXd::Zero(capacity, capacity);
      grown.topLeftCorner(used_, used_) = A_.topLeftCorner(used_, used_);
      A_.swap(grown);
    }
    A_.block(used_, 0, d, used_ + d).setZero();
    offset_[key] = used_;
    used_ += d;
    live_.push_back(key);
  }

  /// Adds M (dims of a x dims of b) to the block (a, b) and its transpose.
  void AddBlock(int a, int b, const MatrixXd& M) {
    const int oa = offset_[a], ob = offset_[b];
    if (oa > ob) {
      A_.block(oa, ob, M.rows(), M.cols()) += M;
    } else if (oa < ob) {
      A_.block(ob, oa, M.cols(), M.rows()) += M.transpose();
    } else {
      A_.block(oa, oa, M.rows(), M.cols()).triangularView<Eigen::Lower>() += M;
    }
  }

  /// Block (a, b) as a dense matrix.
  MatrixXd Block(int a, int b) const {
    const int oa = offset_[a], ob = offset_[b];
    if (oa > ob) return A_.block(oa, ob, dims_[a], dims_[b]);
    if (oa < ob) return A_.block(ob, oa, dims_[b], dims_[a]).transpose();
    return A_.block(oa, oa, dims_[a], dims_[a]).selfadjointView<Eigen::Lower>();
  }

  /// A_{keys, keys} as a full symmetric matrix, in the order of keys.
  MatrixXd Gather(const std::vector<int>& keys) const {
    std::vector<int> at;
    for (int k : keys) {
      for (int i = 0; i < dims_[k]; ++i) at.push_back(offset_[k] + i);
    }
    const int n = static_cast<int>(at.size());
    MatrixXd out(n, n);
    for (int c = 0; c < n; ++c) {
      for (int r = c; r < n; ++r) {
        const int i = std::max(at[r], at[c]), j = std::min(at[r], at[c]);
        out(r, c) = out(c, r) = A_(i, j);
      }
    }
    return out;
  }

  /// A_{keys, all} X_{all} for X given on `keys` (rows in their order): the product with the
  /// symmetric matrix without gathering it (X scattered into the used range).
  MatrixXd Times(const std::vector<int>& keys, const MatrixXd& X) const {
    scatter_.setZero(used_, X.cols());
    int r = 0;
    for (int k : keys) {
      scatter_.middleRows(offset_[k], dims_[k]) = X.middleRows(r, dims_[k]);
      r += dims_[k];
    }
    product_.noalias() = A_.topLeftCorner(used_, used_).selfadjointView<Eigen::Lower>() * scatter_;
    MatrixXd out(X.rows(), X.cols());
    r = 0;
    for (int k : keys) {
      out.middleRows(r, dims_[k]) = product_.middleRows(offset_[k], dims_[k]);
      r += dims_[k];
    }
    return out;
  }

  /// A <- A - U U^T over the whole used range (U: Used() rows).
  void Downdate(const MatrixXd& U) {
    A_.topLeftCorner(used_, used_).selfadjointView<Eigen::Lower>().rankUpdate(U, -1.0);
  }

  /// Removes `key` (its rows and columns must be zero already or are ignored from now on).
  void Remove(int key) {
    const int o = offset_[key], d = dims_[key];
    A_.block(o, 0, d, o + d).setZero();
    A_.block(o, o, used_ - o, d).setZero();
    offset_[key] = -1;
    live_.erase(std::find(live_.begin(), live_.end(), key));
    dead_ += d;
    if (4 * dead_ > used_) Compact();
  }

  /// Writes M into the block (a, b) and its transpose.
  void SetBlock(int a, int b, const MatrixXd& M) {
    const int oa = offset_[a], ob = offset_[b];
    if (oa >= ob) {
      A_.block(oa, ob, M.rows(), M.cols()) = M;
    } else {
      A_.block(ob, oa, M.cols(), M.rows()) = M.transpose();
    }
  }

 private:
  void Compact() {
    std::vector<int> at;
    std::sort(live_.begin(), live_.end(), [&](int a, int b) { return offset_[a] < offset_[b]; });
    int next = 0;
    for (int k : live_) {
      for (int i = 0; i < dims_[k]; ++i) at.push_back(offset_[k] + i);
      offset_[k] = next;
      next += dims_[k];
    }
    const Eigen::Map<const Eigen::VectorXi> idx(at.data(), static_cast<int>(at.size()));
    spare_.resize(A_.rows(), A_.cols());
    spare_.topLeftCorner(next, next) = A_(idx, idx);
    A_.swap(spare_);
    used_ = next;
    dead_ = 0;
  }

  mutable MatrixXd scatter_, product_;  ///< Times' buffers
  MatrixXd spare_;                      ///< Compact's buffer
  std::vector<int> dims_;
  std::vector<int> offset_;
  std::vector<int> live_;
  MatrixXd A_;
  int used_ = 0;
  int dead_ = 0;
};

/// The dims of the rows of a column.
int RowsDim(const LiveMatrix& A, const std::vector<int>& keys) {
  int n = 0;
  for (int k : keys) n += A.Dim(k);
  return n;
}

/// Eliminates `key` from A (file comment); false when its block is not positive definite after
/// `ridge` (a relative ridge, 0 for none) was tried.
bool Eliminate(LiveMatrix* A, int key, double ridge, Column* column, bool* regularized) {
  const int d = A->Dim(key);
  MatrixXd A_vv = A->Block(key, key);
  Eigen::LLT<MatrixXd> llt(A_vv);
  *regularized = false;
  if (llt.info() != Eigen::Success && ridge > 0) {
    const double r = ridge * std::max(A_vv.diagonal().maxCoeff(), 1e-300);
    A_vv.diagonal().array() += r;
    llt.compute(A_vv);
    *regularized = true;
  }
  if (llt.info() != Eigen::Success) return false;
  column->key = key;
  column->L_vv = llt.matrixL();
  column->rows.clear();
  for (int k : A->Live()) {
    if (k != key) column->rows.push_back(k);
  }
  const int m = RowsDim(*A, column->rows);
  MatrixXd B(m, d);
  int r = 0;
  for (int k : column->rows) {
    B.middleRows(r, A->Dim(k)) = A->Block(k, key);
    r += A->Dim(k);
  }
  // L_Sv = B L_vv^-T (Eigen's triangular solve reads element (0, 0) even of an empty right-hand
  // side, so a variable that nothing else shares skips it).
  if (m == 0) {
    column->L_Sv.resize(0, d);
  } else {
    column->L_Sv = llt.matrixL().solve(B.transpose()).transpose();
  }
  static thread_local MatrixXd U;
  U.setZero(A->Used(), d);
  r = 0;
  for (int k : column->rows) {
    U.middleRows(A->Offset(k), A->Dim(k)) = column->L_Sv.middleRows(r, A->Dim(k));
    r += A->Dim(k);
  }
  A->Downdate(U);
  A->Remove(key);
  return true;
}

/// Cov of `key` from the live information: its block of A^-1 (A over the live variables). A
/// point seen once so far has no information along its ray, a direction no other variable
/// couples to: the relative ridge on the points' blocks conditions it without reaching the
/// states.
bool LiveCovariance(const LiveMatrix& A, int key, double point_ridge, core::NavCovariance* P) {
  std::vector<int> keys;
  for (int k : A.Live()) {
    if (k != key) keys.push_back(k);
  }
  keys.push_back(key);
  MatrixXd H = A.Gather(keys);
  int r = 0;
  for (int k : keys) {
    const int d = A.Dim(k);
    if (d == 3) {
      const double ridge = point_ridge * std::max(H.diagonal().segment(r, 3).maxCoeff(), 1e-300);
      H.diagonal().segment(r, 3).array() += ridge;
    }
    r += d;
  }
  const Eigen::VectorXd s = H.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::LLT<MatrixXd> llt(s.asDiagonal() * H * s.asDiagonal());
  if (llt.info() != Eigen::Success) return false;
  const int n = static_cast<int>(H.rows());
  const core::NavCovariance L_nn =
      llt.matrixLLT().bottomRightCorner<kStateDim, kStateDim>().triangularView<Eigen::Lower>();
  const core::NavCovariance L_inv =
      L_nn.triangularView<Eigen::Lower>().solve(core::NavCovariance::Identity());
  const Eigen::Matrix<double, kStateDim, 1> s_n = s.tail<kStateDim>();
  *P = s_n.asDiagonal() * (L_inv.transpose() * L_inv) * s_n.asDiagonal();
  (void)n;
  return true;
}

}  // namespace

MarginalsResult Marginals(int frames, const std::vector<std::pair<int, int>>& point_spans,
                          const std::function<void(int, FrameTerms*)>& terms,
                          const std::vector<int>& filter_frames, bool smooth) {
  MarginalsResult result;
  const int points = static_cast<int>(point_spans.size());
  std::vector<int> dims(frames, kStateDim);
  dims.resize(frames + points, 3);
  std::vector<std::vector<int>> starting(frames), ending(frames);
  for (int j = 0; j < points; ++j) {
    if (point_spans[j].first < 0) continue;  // never seen: no terms
    starting[point_spans[j].first].push_back(frames + j);
    ending[point_spans[j].second].push_back(frames + j);
  }
  LiveMatrix A(dims);
  std::vector<Column> columns;
  Column column;
  size_t next_filter = 0;
  // A point's block may be singular (no parallax): it is conditioned by a tiny ridge, which
  // leaves the states' marginals untouched to the ridge's order.
  constexpr double kPointRidge = 1e-12;
  auto eliminate = [&](int key, double ridge) {
    bool regularized = false;
    if (!Eliminate(&A, key, ridge, &column, &regularized)) return false;
    result.regularized_points += regularized;
    if (smooth) columns.push_back(std::move(column));
    column = Column();
    return true;
  };
  FrameTerms t;
  for (int k = 0; k < frames; ++k) {
    A.Add(k);
    for (int key : starting[k]) A.Add(key);
    t = FrameTerms();
    terms(k, &t);
    const int states = static_cast<int>(t.states_information.rows()) / kStateDim;
    for (int a = 0; a < states; ++a) {
      for (int b = 0; b <= a; ++b) {
        A.AddBlock(t.first_state + a, t.first_state + b,
                   t.states_information.block(kStateDim * a, kStateDim * b, kStateDim, kStateDim));
      }
    }
    for (const PointTerm& p : t.points) {
      const int key = frames + p.point;
      Eigen::Matrix<double, kStateDim, kStateDim> H_xx = Eigen::Matrix<double, 15, 15>::Zero();
      H_xx.topLeftCorner<6, 6>() = p.weight * p.d_r_d_pose.transpose() * p.d_r_d_pose;
      Eigen::Matrix<double, 3, kStateDim> H_px = Eigen::Matrix<double, 3, 15>::Zero();
      H_px.leftCols<6>() = p.weight * p.d_r_d_point.transpose() * p.d_r_d_pose;
      A.AddBlock(k, k, H_xx);
      A.AddBlock(key, k, H_px);
      A.AddBlock(key, key, p.weight * p.d_r_d_point.transpose() * p.d_r_d_point);
    }
    result.max_front = std::max(result.max_front, A.Used());
    if (k >= 1 && !eliminate(k - 1, 0.0)) return result;
    for (int key : ending[k]) {
      if (!eliminate(key, kPointRidge)) return result;
    }
    if (next_filter < filter_frames.size() && filter_frames[next_filter] == k) {
      core::NavCovariance P;
      if (!LiveCovariance(A, k, kPointRidge, &P)) return result;
      result.filtered.push_back(P);
      ++next_filter;
    }
  }
  if (frames > 0 && !eliminate(frames - 1, 0.0)) return result;
  result.ok = true;
  if (!smooth) return result;

  // Selected inverse, last column first (eq. selected_inverse).
  result.smoothed.resize(frames);
  std::vector<int> last_use(frames + points, -1);  // earliest column listing the key
  for (int c = static_cast<int>(columns.size()) - 1; c >= 0; --c) {
    for (int key : columns[c].rows) last_use[key] = c;
  }
  LiveMatrix Z(dims);
  for (int c = static_cast<int>(columns.size()) - 1; c >= 0; --c) {
    const Column& col = columns[c];
    const int d = static_cast<int>(col.L_vv.rows());
    const MatrixXd L_inv = col.L_vv.triangularView<Eigen::Lower>().solve(MatrixXd::Identity(d, d));
    MatrixXd Z_vv = L_inv.transpose() * L_inv;
    MatrixXd Z_Sv;
    if (!col.rows.empty()) {
      Z_Sv = -Z.Times(col.rows, col.L_Sv) * L_inv;
      Z_vv -= L_inv.transpose() * (col.L_Sv.transpose() * Z_Sv);
    }
    Z.Add(col.key);
    Z.SetBlock(col.key, col.key, 0.5 * (Z_vv + Z_vv.transpose()));
    int r = 0;
    for (int key : col.rows) {
      Z.SetBlock(key, col.key, Z_Sv.middleRows(r, Z.Dim(key)));
      r += Z.Dim(key);
    }
    if (col.key < frames) result.smoothed[col.key] = Z_vv;
    for (int key : col.rows) {
      if (last_use[key] == c) Z.Remove(key);
    }
    if (last_use[col.key] == -1 || last_use[col.key] == c) Z.Remove(col.key);
  }
  return result;
}

}  // namespace viomc::estimators::batch
