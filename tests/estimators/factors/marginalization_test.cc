/// Marginalization (normal equations, Schur complement, linear prior) on a small visual-inertial
/// problem: the prior equals the Schur complement of the full information matrix (computed by
/// Ceres' own Problem::Evaluate), and a window with the prior gives the newest state of the full
/// batch problem.
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <memory>

#include "core/camera.h"
#include "core/imu_integration.h"
#include "core/random.h"
#include "core/so3.h"
#include "estimators/factors/imu_factor.h"
#include "estimators/factors/imu_preintegration.h"
#include "estimators/factors/normal_equations.h"
#include "estimators/factors/pose_manifold.h"
#include "estimators/factors/prior_factor.h"
#include "estimators/factors/reprojection_factor.h"
#include "estimators/factors/schur_complement.h"
#include "estimators/triangulation.h"
#include "tests/testing/numeric_jacobian.h"

namespace viomc::estimators::factors {
namespace {

using core::Mat3;
using core::Vec3;

constexpr int kStates = 4;
constexpr int kLandmarks = 16;

/// Four states 0.1 s apart on a curved path, IMU factors between them, a prior on state 0 and
/// landmarks anchored in state 0 (the first half) or state 1, seen by every later state with
/// 0.5 px noise.
struct SmallProblem {
  double pose[kStates][7];
  double motion[kStates][9];
  double landmark[kLandmarks][3];
  int anchor[kLandmarks];
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::vector<FactorRef> factors;
  PoseManifold manifold;
  core::PinholeCamera camera;
  core::Pose g_bc;

  SmallProblem() {
    core::RandomStream rng(21);
    g_bc.R = core::Exp(Vec3(-M_PI / 2, 0, 0));
    const Vec3 gravity_s(0, 0, -9.81);
    core::ImuNoiseDensities noise;
    noise.gyroscope_noise_density *= 10;
    noise.accelerometer_noise_density *= 10;
    noise.gyroscope_random_walk *= 10;
    noise.accelerometer_random_walk *= 10;
    core::Kinematics x{core::Exp(Vec3(0.1, -0.2, 0.3)), Vec3(1, 2, 0.5), Vec3(1.0, 0.2, -0.1)};
    std::vector<core::Kinematics> truth = {x};
    std::vector<ImuPreintegration> preintegrations;
    for (int i = 1; i < kStates; ++i) {
      ImuPreintegration p(Vec3::Zero(), Vec3::Zero(), noise);
      for (int k = 0; k < 40; ++k) {
        const double t = 0.0025 * (40 * (i - 1) + k);
        const Vec3 w(0.3 * std::sin(3 * t), 0.2, 0.1 * std::cos(2 * t));
        const Vec3 a = x.R_sb.transpose() * (Vec3(0.5 * std::cos(t), -0.3, 0.2) - gravity_s);
        p.Integrate({w, a, 0.0025});
        x = core::IntegrateImuStep(x, w, a, 0.0025, gravity_s);
      }
      truth.push_back(x);
      preintegrations.push_back(p);
    }
    for (int i = 0; i < kStates; ++i) {
      SetPose(truth[i].R_sb, truth[i].T_sb, pose[i]);
      Eigen::Map<Eigen::Matrix<double, 9, 1>> m(motion[i]);
      m << truth[i].V_sb, Vec3::Zero(), Vec3::Zero();
    }
    // The prior on state 0, at the truth.
    Eigen::VectorXd prior_std(15);
    prior_std << Vec3::Constant(1e-2), Vec3::Constant(1e-2), Vec3::Constant(1e-2),
        Vec3::Constant(1e-3), Vec3::Constant(1e-2);
    costs.push_back(std::make_unique<PriorFactor>(
        std::vector<Variable>{{pose[0], 7, true}, {motion[0], 9, false}},
        Eigen::MatrixXd(prior_std.cwiseInverse().asDiagonal()), Eigen::VectorXd::Zero(15)));
    factors.push_back({costs.back().get(), nullptr, {pose[0], motion[0]}});
    for (int i = 1; i < kStates; ++i) {
      costs.push_back(std::make_unique<ImuFactor>(preintegrations[i - 1], gravity_s));
      factors.push_back(
          {costs.back().get(), nullptr, {pose[i - 1], motion[i - 1], pose[i], motion[i]}});
    }
    for (int l = 0; l < kLandmarks; ++l) {
      anchor[l] = l < kLandmarks / 2 ? 0 : 1;
      const core::Pose g_sca = GetPose(pose[anchor[l]]) * g_bc;
      const Vec3 X_c(rng.Uniform(-2, 2), rng.Uniform(-1.5, 1.5), rng.Uniform(4, 8));
      const Vec3 X_s = g_sca * X_c;
      Eigen::Map<Vec3> inverse_depth(landmark[l]);
      inverse_depth = PointToInverseDepth(X_c);
      for (int i = anchor[l]; i < kStates; ++i) {
        const core::Pose g_sci = GetPose(pose[i]) * g_bc;
        const core::Vec2 uv =
            camera.Project(g_sci.Inverse() * X_s) + 0.5 * core::Vec2(rng.Normal(), rng.Normal());
        if (i == anchor[l]) {
          costs.push_back(std::make_unique<AnchorReprojectionFactor>(uv, 0.5, &camera));
          factors.push_back({costs.back().get(), nullptr, {landmark[l]}});
        } else {
          costs.push_back(std::make_unique<ReprojectionFactor>(uv, 0.5, &camera, g_bc));
          factors.push_back({costs.back().get(), nullptr, {pose[anchor[l]], pose[i], landmark[l]}});
        }
      }
    }
    // Start away from the truth.
    for (int i = 0; i < kStates; ++i) {
      double d[6] = {0.01 * rng.Normal(), 0.01 * rng.Normal(), 0.01 * rng.Normal(),
                     0.05 * rng.Normal(), 0.05 * rng.Normal(), 0.05 * rng.Normal()};
      double moved[7];
      manifold.Plus(pose[i], d, moved);
      std::copy(moved, moved + 7, pose[i]);
      for (int k = 0; k < 3; ++k) motion[i][k] += 0.05 * rng.Normal();
    }
    for (int l = 0; l < kLandmarks; ++l) landmark[l][2] *= 1.0 + 0.05 * rng.Normal();
  }

  bool TouchesMarginalized(const FactorRef& f) const {
    for (double* b : f.blocks) {
      if (b == pose[0] || b == motion[0]) return true;
      for (int l = 0; l < kLandmarks / 2; ++l) {
        if (b == landmark[l]) return true;
      }
    }
    return false;
  }

  /// A Ceres problem of the given factors (not owning anything).
  std::unique_ptr<ceres::Problem> MakeProblem(const std::vector<FactorRef>& fs) {
    ceres::Problem::Options o;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    auto problem = std::make_unique<ceres::Problem>(o);
    for (const FactorRef& f : fs) {
      problem->AddResidualBlock(const_cast<ceres::CostFunction*>(f.cost), nullptr, f.blocks);
    }
    for (int i = 0; i < kStates; ++i) {
      if (problem->HasParameterBlock(pose[i])) problem->SetManifold(pose[i], &manifold);
    }
    return problem;
  }

  /// The kept variables in window order: states 1.. and the landmarks anchored in state 1.
  std::vector<double*> KeptBlocks() {
    std::vector<double*> blocks;
    for (int i = 1; i < kStates; ++i) {
      blocks.push_back(pose[i]);
      blocks.push_back(motion[i]);
    }
    for (int l = kLandmarks / 2; l < kLandmarks; ++l) blocks.push_back(landmark[l]);
    return blocks;
  }

  /// The prior from marginalizing state 0 and its landmarks at the current values.
  std::unique_ptr<PriorFactor> Marginalize() {
    std::vector<FactorRef> marginalized;
    for (const FactorRef& f : factors) {
      if (TouchesMarginalized(f)) marginalized.push_back(f);
    }
    std::vector<Variable> dense = {{pose[0], 7, true}, {motion[0], 9, false}};
    for (int i = 1; i < kStates; ++i) {
      dense.push_back({pose[i], 7, true});
      dense.push_back({motion[i], 9, false});
    }
    std::vector<Variable> eliminated;
    for (int l = 0; l < kLandmarks / 2; ++l) eliminated.push_back({landmark[l], 3, false});
    NormalEquations eq;
    EXPECT_TRUE(BuildNormalEquations(marginalized, dense, eliminated, &eq));
    return PriorFactor::FromNormalEquations(SchurComplement(eq, 2));
  }

  std::vector<FactorRef> Remaining(const PriorFactor* prior) const {
    std::vector<FactorRef> out;
    for (const FactorRef& f : factors) {
      if (!TouchesMarginalized(f)) out.push_back(f);
    }
    out.push_back({prior, nullptr, prior->Blocks()});
    return out;
  }
};

/// J^T J and J^T r of a problem over the given blocks (tangent space), from Problem::Evaluate.
void InformationOf(ceres::Problem* problem, const std::vector<double*>& blocks, Eigen::MatrixXd* H,
                   Eigen::VectorXd* b) {
  ceres::Problem::EvaluateOptions options;
  options.parameter_blocks = blocks;
  double cost = 0;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  ASSERT_TRUE(problem->Evaluate(options, &cost, &residuals, nullptr, &crs));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
  }
  const Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(residuals.data(), residuals.size());
  *H = J.transpose() * J;
  *b = J.transpose() * r;
}

TEST(Marginalization, PriorIsTheSchurComplementOfTheFullInformation) {
  SmallProblem sp;
  // Full information over [state 0, landmarks of state 0 | kept], from Ceres.
  std::vector<double*> order = {sp.pose[0], sp.motion[0]};
  for (int l = 0; l < kLandmarks / 2; ++l) order.push_back(sp.landmark[l]);
  const int m = 15 + 3 * kLandmarks / 2;
  for (double* b : sp.KeptBlocks()) order.push_back(b);
  auto full = sp.MakeProblem(sp.factors);
  Eigen::MatrixXd H;
  Eigen::VectorXd b;
  InformationOf(full.get(), order, &H, &b);
  const int k = static_cast<int>(H.rows()) - m;
  const Eigen::MatrixXd H_mm_inv = H.topLeftCorner(m, m).inverse();
  const Eigen::MatrixXd H_star =
      H.bottomRightCorner(k, k) - H.bottomLeftCorner(k, m) * H_mm_inv * H.topRightCorner(m, k);
  const Eigen::VectorXd b_star = b.tail(k) - H.bottomLeftCorner(k, m) * H_mm_inv * b.head(m);

  // The remaining factors plus the prior, at the same values.
  const std::unique_ptr<PriorFactor> prior = sp.Marginalize();
  auto reduced = sp.MakeProblem(sp.Remaining(prior.get()));
  Eigen::MatrixXd H_reduced;
  Eigen::VectorXd b_reduced;
  InformationOf(reduced.get(), sp.KeptBlocks(), &H_reduced, &b_reduced);
  // Compared after Jacobi scaling (entries span ~10 orders of magnitude).
  const Eigen::VectorXd d = H_star.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled_star = d.asDiagonal() * H_star * d.asDiagonal();
  const Eigen::MatrixXd scaled_reduced = d.asDiagonal() * H_reduced * d.asDiagonal();
  const double H_error = (scaled_star - scaled_reduced).cwiseAbs().maxCoeff();
  const double b_error = (d.asDiagonal() * (b_star - b_reduced)).cwiseAbs().maxCoeff();
  EXPECT_LT(H_error, 1e-8);
  EXPECT_LT(b_error, 1e-6 * std::max(1.0, (d.asDiagonal() * b_star).cwiseAbs().maxCoeff()));
  std::printf("Schur complement vs prior: max scaled |dH| %.3g, max scaled |db| %.3g\n", H_error,
              b_error);
}

ceres::Solver::Options TightOptions() {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = 200;
  o.function_tolerance = 1e-16;
  o.gradient_tolerance = 1e-16;
  o.parameter_tolerance = 1e-16;
  o.num_threads = 1;
  return o;
}

TEST(Marginalization, WindowWithPriorGivesTheBatchNewestState) {
  SmallProblem sp;
  auto full = sp.MakeProblem(sp.factors);
  ceres::Solver::Summary summary;
  ceres::Solve(TightOptions(), full.get(), &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  const core::Pose g_batch = GetPose(sp.pose[kStates - 1]);
  const Vec3 V_batch = Eigen::Map<const Vec3>(sp.motion[kStates - 1]);

  // Marginalize at the batch solution, move the kept states away, solve the window again.
  const std::unique_ptr<PriorFactor> prior = sp.Marginalize();
  core::RandomStream rng(22);
  for (int i = 1; i < kStates; ++i) {
    double d[6] = {0.005 * rng.Normal(), 0.005 * rng.Normal(), 0.005 * rng.Normal(),
                   0.02 * rng.Normal(),  0.02 * rng.Normal(),  0.02 * rng.Normal()};
    double moved[7];
    sp.manifold.Plus(sp.pose[i], d, moved);
    std::copy(moved, moved + 7, sp.pose[i]);
    for (int k = 0; k < 3; ++k) sp.motion[i][k] += 0.02 * rng.Normal();
  }
  auto reduced = sp.MakeProblem(sp.Remaining(prior.get()));
  ceres::Solve(TightOptions(), reduced.get(), &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  const core::Pose g_window = GetPose(sp.pose[kStates - 1]);
  const Vec3 V_window = Eigen::Map<const Vec3>(sp.motion[kStates - 1]);
  const double rotation = core::RotationAngle(g_batch.R.transpose() * g_window.R);
  const double position = (g_batch.T - g_window.T).norm();
  const double velocity = (V_batch - V_window).norm();
  EXPECT_LT(rotation, 1e-8);
  EXPECT_LT(position, 1e-7);
  EXPECT_LT(velocity, 1e-7);
  std::printf("window with prior vs batch, newest state: %.3g rad, %.3g m, %.3g m/s\n", rotation,
              position, velocity);
}

TEST(NormalEquations, AManyBlockFactorGivesTheSameEquationsByOneProduct) {
  // A prior over 2 poses, 2 motions and 30 landmarks (34 blocks: more than the 24 above which
  // BuildNormalEquations forms J^T J by one product) away from its x0. With one pose left out
  // of the variables (a fixed block) the same factor is accumulated pair by pair, and the
  // equations over the other blocks are the same sub-block: both sum the same m = 120 products
  // per entry, so they agree to rounding, 1e-12 of the largest entry.
  constexpr int kPriorLandmarks = 30;
  core::RandomStream rng(5);
  double poses[2][7], motions[2][9], points[kPriorLandmarks][3];
  std::vector<Variable> variables;
  for (int i = 0; i < 2; ++i) {
    SetPose(core::Exp(Vec3(0.1 * i, 0.2, -0.3)), Vec3(i, 2.0, 0.5), poses[i]);
    for (double& x : motions[i]) x = rng.Normal();
    variables.push_back({poses[i], 7, true});
    variables.push_back({motions[i], 9, false});
  }
  for (auto& p : points) {
    for (double& x : p) x = rng.Normal();
    variables.push_back({p, 3, false});
  }
  const int dim = 2 * (6 + 9) + 3 * kPriorLandmarks;
  Eigen::MatrixXd J(120, dim);
  Eigen::VectorXd r0(120);
  for (Eigen::Index i = 0; i < J.size(); ++i) J.data()[i] = rng.Normal();
  for (Eigen::Index i = 0; i < r0.size(); ++i) r0(i) = rng.Normal();
  PriorFactor prior(variables, J, r0);
  // Off x0, so that the pose columns carry the right Jacobian's correction and r != r0.
  SetPose(GetPose(poses[1]).R * core::Exp(Vec3(0.05, -0.02, 0.03)), Vec3(1.1, 2.0, 0.4), poses[1]);
  for (auto& p : points) p[1] += 0.1;
  const std::vector<FactorRef> factors = {{&prior, nullptr, prior.Blocks()}};
  // The equations' order is the factor's reversed, so that blocks above the diagonal there are
  // below it in the factor's J^T J.
  const std::vector<Variable> order(variables.rbegin(), variables.rend());
  NormalEquations whole, pairwise;
  ASSERT_TRUE(BuildNormalEquations(factors, order, {}, &whole));
  const std::vector<Variable> fewer(order.begin(), order.end() - 1);  // pose 0 fixed
  ASSERT_TRUE(BuildNormalEquations(factors, fewer, {}, &pairwise));
  const int n = pairwise.Dim();
  ASSERT_EQ(n, dim - 6);
  const double scale = whole.H.cwiseAbs().maxCoeff();
  EXPECT_GT(scale, 1.0);
  EXPECT_LT((whole.H.topLeftCorner(n, n) - pairwise.H).cwiseAbs().maxCoeff(), 1e-12 * scale);
  EXPECT_LT((whole.b.head(n) - pairwise.b).cwiseAbs().maxCoeff(),
            1e-12 * whole.b.cwiseAbs().maxCoeff());
  EXPECT_EQ(whole.H, whole.H.transpose());
}

}  // namespace
}  // namespace viomc::estimators::factors
