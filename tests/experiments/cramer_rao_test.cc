/// The Cramer-Rao bound: a linear-Gaussian problem whose bound is the Kalman filter's and the
/// Rauch-Tung-Striebel smoother's covariance in closed form, and the bound of a short world
/// against the inverse of the information built from numerical derivatives of the same factors
/// at the truth.
#include "experiments/cramer_rao.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "core/random.h"
#include "estimators/batch/time_ordered_marginals.h"
#include "estimators/factors/pose_manifold.h"
#include "experiments/trial_runner.h"

namespace viomc::experiments {
namespace {

using estimators::batch::FrameTerms;
using estimators::batch::kStateDim;
using Mat = Eigen::MatrixXd;

Mat RandomMatrix(core::RandomStream* rng, int rows, int cols, double scale) {
  Mat M(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int c = 0; c < cols; ++c) M(i, c) = scale * rng->Normal();
  }
  return M;
}

TEST(CramerRao, LinearGaussianBoundsAreTheKalmanAndRtsCovariances) {
  // x_k = F x_{k-1} + w (w ~ N(0, Q)), y_k = G x_k + v (v ~ N(0, R)), x_0 ~ N(., P0). For a
  // linear-Gaussian model the Fisher information is the same at every point, and its inverse's
  // blocks are the Kalman filter's P_k|k (information of data up to k) and the RTS smoother's
  // P_k|N (all data), computed here by their recursions.
  core::RandomStream rng(21);
  const int n = 8, m = 4;
  const Mat F = Mat::Identity(kStateDim, kStateDim) + RandomMatrix(&rng, kStateDim, kStateDim, 0.1);
  const Mat Aq = RandomMatrix(&rng, kStateDim, kStateDim, 0.3);
  const Mat Q = Aq * Aq.transpose() + 0.01 * Mat::Identity(kStateDim, kStateDim);
  const Mat G = RandomMatrix(&rng, m, kStateDim, 1.0);
  const Mat R = 0.5 * Mat::Identity(m, m);
  const Mat P0 = 2.0 * Mat::Identity(kStateDim, kStateDim);
  const Mat Qi = Q.inverse(), Ri = R.inverse();
  auto terms = [&](int k, FrameTerms* t) {
    const Mat measurement = G.transpose() * Ri * G;
    if (k == 0) {
      t->first_state = 0;
      t->states_information = P0.inverse() + measurement;
      return;
    }
    // Residual Q^-1/2 (x_k - F x_{k-1}): information [F^T Q^-1 F, -F^T Q^-1; -Q^-1 F, Q^-1].
    Mat H = Mat::Zero(2 * kStateDim, 2 * kStateDim);
    H.topLeftCorner(kStateDim, kStateDim) = F.transpose() * Qi * F;
    H.topRightCorner(kStateDim, kStateDim) = -F.transpose() * Qi;
    H.bottomLeftCorner(kStateDim, kStateDim) = -Qi * F;
    H.bottomRightCorner(kStateDim, kStateDim) = Qi + measurement;
    t->first_state = k - 1;
    t->states_information = H;
  };
  std::vector<int> all;
  for (int k = 0; k < n; ++k) all.push_back(k);
  const estimators::batch::MarginalsResult bound =
      estimators::batch::Marginals(n, {}, terms, all, true);
  ASSERT_TRUE(bound.ok);
  // Kalman filter, then RTS.
  std::vector<Mat> filtered(n), predicted(n), smoothed(n);
  Mat P = P0;
  for (int k = 0; k < n; ++k) {
    if (k > 0) P = F * P * F.transpose() + Q;
    predicted[k] = P;
    const Mat K = P * G.transpose() * (G * P * G.transpose() + R).inverse();
    P = (Mat::Identity(kStateDim, kStateDim) - K * G) * P;
    filtered[k] = P;
  }
  smoothed[n - 1] = filtered[n - 1];
  for (int k = n - 2; k >= 0; --k) {
    const Mat C = filtered[k] * F.transpose() * predicted[k + 1].inverse();
    smoothed[k] = filtered[k] + C * (smoothed[k + 1] - predicted[k + 1]) * C.transpose();
  }
  for (int k = 0; k < n; ++k) {
    // Both sides are exact up to the rounding of a few 15x15 inversions of condition ~1e3.
    EXPECT_LT((bound.filtered[k] - filtered[k]).norm(), 1e-10 * filtered[k].norm()) << k;
    EXPECT_LT((bound.smoothed[k] - smoothed[k]).norm(), 1e-10 * smoothed[k].norm()) << k;
  }
}

TEST(CramerRao, BoundIsTheInverseOfTheNumericallyDifferentiatedInformationAtTheTruth) {
  // 0.2 s: 6 frames, a few hundred points. The information J^T J with J by central differences
  // of every residual of the same problem (Ceres evaluating the factors) on each tangent
  // direction, inverted densely after Jacobi scaling.
  simulation::WorldOptions w;
  w.trajectory.duration_s = 0.2;
  const simulation::World world = simulation::MakeWorld(w);
  simulation::TrialOptions trial;
  trial.corruption.sigma_px = 1.0;
  const core::NavCovariance P0 = RunOptions{}.Prior();
  const CramerRaoBound bound = ComputeCramerRaoBound(world, trial, P0, {0.1});
  ASSERT_TRUE(bound.ok) << bound.why;
  ASSERT_EQ(bound.smoothing.size(), world.frames.size());

  const auto problem = ProblemAtTruth(world, trial, P0);
  ceres::Problem::Options o;
  o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(o);
  problem->AddTo(&ceres_problem);
  struct Block {
    double* values;
    int size;
    bool pose;
  };
  std::vector<Block> blocks;
  for (int k = 0; k < problem->States(); ++k) {
    auto& s = problem->mutable_states()[k];
    blocks.push_back({s.pose.data(), 7, true});
    blocks.push_back({s.motion.data(), 9, false});
  }
  for (int j = 0; j < problem->Points(); ++j)
    blocks.push_back({problem->mutable_point(j), 3, false});
  auto residuals = [&] {
    std::vector<double> r;
    ceres::Problem::EvaluateOptions e;
    e.apply_loss_function = false;
    ceres_problem.Evaluate(e, nullptr, &r, nullptr, nullptr);
    return Eigen::Map<Eigen::VectorXd>(r.data(), r.size()).eval();
  };
  const Eigen::VectorXd r0 = residuals();
  // Every residual is zero at the truth (noise-free IMU, perfect pixels), to rounding.
  EXPECT_LT(r0.cwiseAbs().maxCoeff(), 1e-6);
  int cols = 0;
  for (const Block& b : blocks) cols += b.pose ? 6 : b.size;
  Mat J(r0.size(), cols);
  estimators::factors::PoseManifold manifold;
  // Central differences: truncation ~h^2 |r'''| and rounding ~1e-16 |r terms| / h; h = 1e-6 keeps
  // both below ~1e-8 of the derivatives (residuals are whitened, so each is O(1) per sigma).
  constexpr double h = 1e-6;
  int col = 0;
  for (const Block& b : blocks) {
    const std::vector<double> saved(b.values, b.values + b.size);
    for (int i = 0; i < (b.pose ? 6 : b.size); ++i) {
      Eigen::VectorXd plus, minus;
      for (double sign : {1.0, -1.0}) {
        if (b.pose) {
          double delta[6] = {0, 0, 0, 0, 0, 0};
          delta[i] = sign * h;
          manifold.Plus(saved.data(), delta, b.values);
        } else {
          b.values[i] = saved[i] + sign * h;
        }
        (sign > 0 ? plus : minus) = residuals();
        std::copy(saved.begin(), saved.end(), b.values);
      }
      J.col(col++) = (plus - minus) / (2 * h);
    }
  }
  const Mat H = J.transpose() * J;
  const Eigen::VectorXd d = H.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::LLT<Mat> llt(d.asDiagonal() * H * d.asDiagonal());
  ASSERT_EQ(llt.info(), Eigen::Success);
  const Mat C = d.asDiagonal() * llt.solve(Mat::Identity(cols, cols)) * d.asDiagonal();
  double worst = 0.0;
  for (int k = 0; k < problem->States(); ++k) {
    const Mat expected = C.block(kStateDim * k, kStateDim * k, kStateDim, kStateDim);
    worst = std::max(worst, (bound.smoothing[k] - expected).norm() / expected.norm());
  }
  const Mat last = C.block(kStateDim * (problem->States() - 1), kStateDim * (problem->States() - 1),
                           kStateDim, kStateDim);
  std::printf("bound vs numerical information: worst relative block difference %.3g\n", worst);
  // Relative errors ~1e-8 in J give ~1e-8 times the scaled condition in the inverse's blocks;
  // measured 1.4e-8, so 1e-4 leaves room for the conditioning and still catches any wrong
  // Jacobian entry or assembly (those give O(1) differences). The filtering bound at the last
  // frame is the smoothing one there.
  EXPECT_LT(worst, 1e-4);
  EXPECT_LT((bound.filtering.back() - last).norm(), 1e-4 * last.norm());
}

}  // namespace
}  // namespace viomc::experiments
