#include "estimators/factors/prior_factor.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/so3.h"
#include "estimators/factors/pose_manifold.h"
#include "estimators/factors/schur_complement.h"

namespace viomc::estimators::factors {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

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
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (Hs + Hs.transpose()));
  const Eigen::VectorXd& s = eig.eigenvalues();
  const double floor = kRelativeEigenvalueFloor * std::max(s.maxCoeff(), 0.0);
  int kept = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) kept += s(i) > floor && s(i) > 0;
  Eigen::MatrixXd J(kept, eq.Dim());
  Eigen::VectorXd r0(kept);
  const Eigen::VectorXd b_scaled = d.asDiagonal() * eq.b;
  int row = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (!(s(i) > floor && s(i) > 0)) continue;
    const Eigen::VectorXd u = eig.eigenvectors().col(i);
    J.row(row) = std::sqrt(s(i)) * (u.array() / d.array()).matrix().transpose();
    r0(row) = u.dot(b_scaled) / std::sqrt(s(i));
    ++row;
  }
  return std::make_unique<PriorFactor>(eq.variables, J, r0);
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
