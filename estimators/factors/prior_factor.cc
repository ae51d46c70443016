#include "estimators/factors/prior_factor.h"

#include <algorithm>
#include <cmath>

#include "core/so3.h"
#include "estimators/factors/pose_manifold.h"
#include "estimators/factors/schur_complement.h"

namespace viomc::estimators::factors {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

namespace {

/// A pivot's diagonal is at least this fraction of the largest remaining one
/// (BlockPivotedCholesky): the factor follows the variables' order unless a variable's
/// remaining information is under a tenth of the largest, which bounds the growth of round-off.
constexpr double kPivotThreshold = 0.1;

/// The prior's rows go to Ceres in about this many pieces (Pieces): Ceres' cost per pair of
/// parameter blocks in a residual block is paid once per piece, its cost per entry drops from
/// n^3 for one piece to ~n^3 / 3 for many.
constexpr int kPieces = 8;

}  // namespace

PriorFactor::PriorFactor(const std::vector<Variable>& variables, const Eigen::MatrixXd& J,
                         const Eigen::VectorXd& r0)
    : variables_(variables), J_(J), r0_(r0) {
  set_num_residuals(static_cast<int>(J.rows()));
  int offset = 0;
  for (const Variable& v : variables_) {
    mutable_parameter_block_sizes()->push_back(v.size);
    x0_.emplace_back(v.values, v.values + v.size);
    offsets_.push_back(offset);
    offset += v.TangentSize();
  }
}

std::unique_ptr<PriorFactor> PriorFactor::FromNormalEquations(const NormalEquations& eq) {
  const Eigen::VectorXd d = JacobiScaling(eq.H);
  const Eigen::MatrixXd Hs = d.asDiagonal() * eq.H * d.asDiagonal();
  std::vector<int> sizes;
  for (const Variable& v : eq.variables) sizes.push_back(v.TangentSize());
  // Hs has a unit diagonal (where H's is positive), so the floor is relative.
  const BlockSquareRoot root =
      BlockPivotedCholesky(Hs, sizes, kRelativeEigenvalueFloor, kPivotThreshold);
  // R^T r0 = D b* on the pivot columns: forward substitution in pivot order.
  const Eigen::VectorXd b_scaled = d.asDiagonal() * eq.b;
  const Eigen::Index rank = root.R.rows();
  Eigen::VectorXd r0(rank);
  for (Eigen::Index k = 0; k < rank; ++k) {
    const int c = root.pivots[k];
    r0(k) = (b_scaled(c) - root.R.col(c).head(k).dot(r0.head(k))) / root.R(k, c);
  }
  const Eigen::MatrixXd J = root.R * d.cwiseInverse().asDiagonal();
  auto prior = std::make_unique<PriorFactor>(eq.variables, J, r0);
  // The pieces: runs of whole blocks, each at least 1 / kPieces of the rows (Pieces).
  const int least = static_cast<int>((rank + kPieces - 1) / kPieces);
  for (const int count : root.block_rows) {
    if (prior->piece_rows_.empty() || prior->piece_rows_.back() >= least) {
      prior->piece_rows_.push_back(0);
    }
    prior->piece_rows_.back() += count;
  }
  return prior;
}

PriorFactor::PriorFactor(const std::vector<Variable>& variables,
                         const std::vector<std::vector<double>>& x0, const Eigen::MatrixXd& J,
                         const Eigen::VectorXd& r0)
    : PriorFactor(variables, J, r0) {
  x0_ = x0;
}

std::vector<std::unique_ptr<PriorFactor>> PriorFactor::Pieces() const {
  std::vector<std::unique_ptr<PriorFactor>> pieces;
  std::vector<int> rows = piece_rows_;
  if (rows.empty()) rows.push_back(static_cast<int>(J_.rows()));
  Eigen::Index begin = 0;
  for (const int count : rows) {
    if (count == 0) continue;
    const auto block = J_.middleRows(begin, count);
    std::vector<Variable> variables;
    std::vector<std::vector<double>> x0;
    std::vector<int> columns;
    for (size_t k = 0; k < variables_.size(); ++k) {
      const int size = variables_[k].TangentSize();
      if ((block.middleCols(offsets_[k], size).array() == 0.0).all()) continue;
      variables.push_back(variables_[k]);
      x0.push_back(x0_[k]);
      for (int i = 0; i < size; ++i) columns.push_back(offsets_[k] + i);
    }
    Eigen::MatrixXd J(count, static_cast<Eigen::Index>(columns.size()));
    for (size_t i = 0; i < columns.size(); ++i) J.col(i) = block.col(columns[i]);
    pieces.push_back(std::make_unique<PriorFactor>(variables, x0, J, r0_.segment(begin, count)));
    begin += count;
  }
  return pieces;
}

std::vector<double*> PriorFactor::Blocks() const {
  std::vector<double*> blocks;
  for (const Variable& v : variables_) blocks.push_back(v.values);
  return blocks;
}

bool PriorFactor::Evaluate(double const* const* parameters, double* residuals,
                           double** jacobians) const {
  const int dim = static_cast<int>(J_.cols());
  Eigen::VectorXd dx(dim);
  std::vector<core::Mat3> Jr_inv(variables_.size());
  PoseManifold manifold;
  for (size_t k = 0; k < variables_.size(); ++k) {
    const Variable& v = variables_[k];
    if (v.is_pose) {
      manifold.Minus(parameters[k], x0_[k].data(), dx.data() + offsets_[k]);
      Jr_inv[k] = core::RightJacobianInverse(dx.segment<3>(offsets_[k]));
    } else {
      for (int i = 0; i < v.size; ++i) dx(offsets_[k] + i) = parameters[k][i] - x0_[k][i];
    }
  }
  Eigen::Map<Eigen::VectorXd>(residuals, J_.rows()) = r0_ + J_ * dx;
  if (!jacobians) return true;
  for (size_t k = 0; k < variables_.size(); ++k) {
    if (!jacobians[k]) continue;
    const Variable& v = variables_[k];
    Eigen::Map<RowMajor> out(jacobians[k], J_.rows(), v.size);
    if (v.is_pose) {
      Eigen::MatrixXd D = J_.middleCols(offsets_[k], 6);
      D.leftCols<3>() = (D.leftCols<3>() * Jr_inv[k]).eval();
      out = D * PoseManifold::MinusJacobianAt(parameters[k]);
    } else {
      out = J_.middleCols(offsets_[k], v.size);
    }
  }
  return true;
}

}  // namespace viomc::estimators::factors
