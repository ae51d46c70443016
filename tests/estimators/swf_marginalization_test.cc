/// The smoother's marginalization with landmarks in the prior (estimators/swf/marginalization.h):
/// the prior it builds holds each piece of information once, and with first-estimate Jacobians
/// none along global position and yaw.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <iterator>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/so3.h"
#include "estimators/factors/normal_equations.h"
#include "estimators/factors/pose_manifold.h"
#include "estimators/factors/schur_complement.h"
#include "estimators/swf/marginalization.h"
#include "estimators/swf/window.h"
#include "estimators/triangulation.h"

namespace viomc::estimators::swf {
namespace {

using core::Vec3;
using factors::NormalEquations;
using factors::PriorFactor;
using factors::Variable;

constexpr int kStates = 5;
constexpr int kPoints = 8;
/// Which states see point k (bit i: state i). Points 0 and 6 are seen only by states 0 and 1,
/// so they leave with state 1; the others live on in the prior or never enter it (point 5).
constexpr int kSeen[kPoints] = {0b00011, 0b11111, 0b01101, 0b10110,
                                0b00111, 0b11100, 0b00011, 0b01010};

/// Five states 0.1 s apart moving along x at ~1 m/s, turning slightly, with eight points 4-6 m
/// in front; sightings a fraction of a pixel off the projections, landmarks and IMU factors a
/// little off the states, so that residuals are not zero. Landmarks are anchored in constant
/// copies of their first state's pose (Window::set_fixed_anchors), no robust loss.
struct Scene {
  SensorModel sensors;
  Window window{sensors, nullptr, 16};
  std::vector<Vec3> points;

  /// start_prior: the information of the prior on state 0 (b = 0.1 H 1: not at its minimum).
  explicit Scene(const Eigen::Matrix<double, 15, 15>& start_prior) {
    window.set_fixed_anchors(true);
    std::vector<core::NavState> x(kStates);
    for (int i = 0; i < kStates; ++i) {
      x[i].t_ns = i * 100'000'000;
      x[i].R_sb = core::Exp(Vec3(0.02 * i, -0.01 * i, 0.05 * i));
      x[i].T_sb = Vec3(0.1 * i, 0.02 * i * i, 0.01 * i);
      x[i].V_sb = Vec3(1.0, 0.04 * i, 0.1);
      x[i].b_g = Vec3(1e-3, -2e-3, 5e-4);
      x[i].b_a = Vec3(0.01, 0.02, -0.01);
    }
    const core::Pose g_sc2 = core::Pose{x[2].R_sb, x[2].T_sb} * sensors.g_bc;
    for (int k = 0; k < kPoints; ++k) {
      points.push_back(g_sc2 * Vec3(0.4 * std::sin(k), 0.3 * std::cos(1.7 * k), 4.0 + 0.3 * k));
    }
    window.Reset(x[0]);
    NormalEquations eq;
    State& s0 = *window.states().front();
    eq.variables = {s0.PoseVariable(), s0.MotionVariable()};
    eq.offsets = {0, 6};
    eq.H = start_prior;
    eq.b = 0.1 * start_prior * Eigen::VectorXd::Ones(15);
    window.SetPrior(PriorFactor::FromNormalEquations(eq));
    for (int i = 0; i < kStates; ++i) {
      if (i > 0) {
        factors::ImuPreintegration p(x[i - 1].b_g, x[i - 1].b_a, sensors.imu);
        // 40 ticks of 2.5 ms as the simulator's IMU gives them (one 0.1 s step would lack
        // the position noise of the ticks and make the factor ~1e8 times stiffer).
        p.Integrate(std::vector<factors::ImuStep>(
            40, factors::ImuStep{Vec3(0.2, -0.1, 0.5), Vec3(0.3, 0.1, 9.9), 0.0025}));
        window.AddState(x[i].t_ns, x[i],
                        std::make_unique<factors::ImuFactor>(p, sensors.gravity_s));
      }
      const core::Pose g_sc = core::Pose{x[i].R_sb, x[i].T_sb} * sensors.g_bc;
      core::FeatureFrame f;
      f.t_ns = x[i].t_ns;
      for (int k = 0; k < kPoints; ++k) {
        if (!(kSeen[k] >> i & 1)) continue;
        const core::Vec2 uv = sensors.camera.Project(g_sc.Inverse() * points[k]);
        f.features.push_back({k, uv + 0.3 * core::Vec2(std::sin(3.0 * k + i), std::cos(k - i))});
      }
      window.AddSightings(f);
      for (int k = 0; k < kPoints; ++k) {
        if ((kSeen[k] & ((1 << i) - 1)) || !(kSeen[k] >> i & 1)) continue;  // first seen in i
        auto l = std::make_unique<Landmark>();
        l->track_id = k;
        window.AnchorAt(l.get(), window.states().back()->id);
        double values[3];
        l->inverse_depth = values;
        Eigen::Map<Vec3> values_out(values);
        values_out = PointToInverseDepth(g_sc.Inverse() * points[k]) + Vec3(1e-3, -2e-3, 3e-3);
        EXPECT_TRUE(window.AddLandmark(std::move(l)));
      }
    }
  }

  /// Marginalizes the oldest state as the smoother does (Swf's RemoveOldest).
  std::vector<int64_t> MarginalizeOldest(bool first_estimates, bool first_estimate_landmarks = true,
                                         bool transport_null_space = false) {
    Marginalized m = MarginalizeOldestKeepingLandmarks(
        &window, first_estimates, first_estimate_landmarks, transport_null_space);
    EXPECT_NE(m.prior, nullptr);
    window.RemoveOldest(&m.eliminated);
    window.SetPrior(std::move(m.prior));
    return m.eliminated;
  }

  /// The landmark variable whose values are at `values`, nullptr if none.
  const Landmark* LandmarkAt(const double* values) const {
    for (const auto& [track, l] : window.landmarks()) {
      if (l->inverse_depth == values) return l.get();
    }
    return nullptr;
  }
};

Eigen::Matrix<double, 15, 15> DiagonalPrior() {
  Eigen::Matrix<double, 15, 1> d;
  d << 1e4, 2e4, 3e4, 1e4, 1e4, 1e4, 1e2, 1e2, 1e2, 1e6, 1e6, 1e6, 1e4, 1e4, 1e4;
  return d.asDiagonal();
}

/// Every variable of the window's problem, states first (window order), then the landmarks (by
/// track).
std::vector<Variable> WindowVariables(Window& window) {
  std::vector<Variable> v;
  for (const auto& s : window.states()) {
    v.push_back(s->PoseVariable());
    v.push_back(s->MotionVariable());
  }
  for (const auto& [track, l] : window.landmarks()) v.push_back(l->Variable());
  return v;
}

/// After the sequential marginalizations: the window's variables are still `kept` (same
/// blocks), and the normal equations of everything left in it (the prior and the factors that
/// stay) equal the batch's Schur complement `marginal` to 1e-6 in Jacobi-scaled terms (the
/// tolerance argued in ThePriorIsTheMarginalOfTheBatchInformation). Rules out a vacuous
/// comparison too: the prior carries most of what the kept states know.
void ExpectWindowPriorIsTheMarginal(Window& w, const std::vector<Variable>& kept,
                                    const NormalEquations& marginal) {
  const std::vector<Variable> now = WindowVariables(w);
  ASSERT_EQ(now.size(), kept.size());
  for (size_t i = 0; i < now.size(); ++i) ASSERT_EQ(now[i].values, kept[i].values);
  NormalEquations sequential;
  ASSERT_TRUE(factors::BuildNormalEquations(w.AllFactors(), kept, {}, &sequential));
  ASSERT_EQ(marginal.Dim(), sequential.Dim());
  const Eigen::VectorXd d = factors::JacobiScaling(marginal.H);
  const Eigen::MatrixXd dH = d.asDiagonal() * (sequential.H - marginal.H) * d.asDiagonal();
  const Eigen::VectorXd db = d.asDiagonal() * (sequential.b - marginal.b);
  EXPECT_LT(dH.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(db.cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, (d.asDiagonal() * marginal.b).norm()));
  EXPECT_GT((d.asDiagonal() * marginal.H * d.asDiagonal()).cwiseAbs().maxCoeff(), 0.5);
}

TEST(SwfMarginalization, ThePriorIsTheMarginalOfTheBatchInformation) {
  // Marginalizing states 0 and 1 one after the other (with the landmarks that leave with them)
  // and adding the factors that stay must give the same normal equations over the kept
  // variables as the batch: every factor of the window linearized at the same values, states
  // 0, 1 and the leaving landmarks eliminated by one Schur complement. The values do not change
  // between the steps, so the linearization point is the same and, the problem being linear-
  // Gaussian at that point, the two are equal up to rounding and the prior's eigenvalue floor
  // (1e-10 of the largest scaled eigenvalue): 1e-6 in the Jacobi-scaled equations, whose
  // entries are at most 1 in size. A sighting or IMU factor counted twice (kept as a factor
  // and in the prior) or dropped changes entries by O(1) there.
  Scene scene(DiagonalPrior());
  Window& w = scene.window;
  // The batch first (marginalizing destroys the factors): states 0, 1 and points 0, 6 first,
  // then the kept variables in the order WindowVariables will list them afterwards.
  std::vector<Variable> batch_dense, kept;
  for (const Variable& v : WindowVariables(w)) {
    const bool leaves = v.values == w.states()[0]->pose || v.values == w.states()[0]->motion ||
                        v.values == w.states()[1]->pose || v.values == w.states()[1]->motion ||
                        v.values == w.landmarks().at(0)->inverse_depth ||
                        v.values == w.landmarks().at(6)->inverse_depth;
    (leaves ? batch_dense : kept).push_back(v);
  }
  const int leaving = static_cast<int>(batch_dense.size());
  ASSERT_EQ(leaving, 4 + 2);
  batch_dense.insert(batch_dense.end(), kept.begin(), kept.end());
  NormalEquations batch;
  ASSERT_TRUE(factors::BuildNormalEquations(w.AllFactors(), batch_dense, {}, &batch));
  const NormalEquations marginal = factors::SchurComplement(batch, leaving);

  std::vector<int64_t> eliminated = scene.MarginalizeOldest(true);
  EXPECT_TRUE(eliminated.empty());  // every point seen by state 0 is seen again later
  eliminated = scene.MarginalizeOldest(true);
  EXPECT_EQ(eliminated, (std::vector<int64_t>{0, 6}));
  ASSERT_EQ(w.states().size(), 3u);
  // What stays: no sighting of states 0 and 1; points 0, 6 gone; the prior reads landmarks.
  EXPECT_EQ(w.landmarks().size(), 6u);
  int prior_landmarks = 0;
  for (const auto& [track, l] : w.landmarks()) {
    for (const Sighting& s : l->sightings) EXPECT_GE(s.state_id, 2);
    prior_landmarks += w.InPrior(*l);
  }
  EXPECT_EQ(prior_landmarks, 5);  // points 1, 2, 3, 4, 7: seen by 0 or 1, and by 2-4
  EXPECT_FALSE(w.InPrior(*w.landmarks().at(5)));  // seen by 2-4 only

  ExpectWindowPriorIsTheMarginal(w, kept, marginal);
}

TEST(SwfMarginalization, ANonKeyframesPriorIsTheMarginalOfTheBatchInformation) {
  // As above, but a state inside the window leaves first, as a non-keyframe does
  // (marginalize_non_keyframes): state 2 with the prior, both its IMU factors 1 -> 2 -> 3 and
  // its sightings, then the oldest state 0. Every point state 2 sees is seen by other states, so
  // no landmark leaves; the batch eliminates states 0 and 2 only. Same tolerances (1e-6 in the
  // Jacobi-scaled equations) and the same reasoning: one linearization point, linear-Gaussian
  // there, so only rounding and the prior's eigenvalue floor separate the two, while a factor
  // counted twice or dropped (the IMU factor 2 -> 3 left in the window, a sighting of state 2
  // dropped as Window::DropNewest does) changes scaled entries by O(1).
  Scene scene(DiagonalPrior());
  Window& w = scene.window;
  const double* leaving[4] = {w.states()[0]->pose, w.states()[0]->motion, w.states()[2]->pose,
                              w.states()[2]->motion};
  std::vector<Variable> batch_dense, kept;
  for (const Variable& v : WindowVariables(w)) {
    const bool leaves = std::find(std::begin(leaving), std::end(leaving), v.values) !=
                        std::end(leaving);
    (leaves ? batch_dense : kept).push_back(v);
  }
  ASSERT_EQ(batch_dense.size(), 4u);
  batch_dense.insert(batch_dense.end(), kept.begin(), kept.end());
  NormalEquations batch;
  ASSERT_TRUE(factors::BuildNormalEquations(w.AllFactors(), batch_dense, {}, &batch));
  const NormalEquations marginal = factors::SchurComplement(batch, 4);

  const int64_t id2 = w.states()[2]->id;
  Marginalized m = MarginalizeStateKeepingLandmarks(&w, 2, true);
  ASSERT_NE(m.prior, nullptr);
  EXPECT_TRUE(m.eliminated.empty());
  w.RemoveState(2, m.eliminated);
  w.SetPrior(std::move(m.prior));
  ASSERT_EQ(w.states().size(), 4u);
  EXPECT_EQ(w.FindState(id2), nullptr);
  EXPECT_EQ(w.states()[2]->imu_block, nullptr);  // 1 -> 3: held by the prior only
  EXPECT_NE(w.states()[3]->imu_block, nullptr);
  for (const auto& [track, l] : w.landmarks()) {
    for (const Sighting& s : l->sightings) EXPECT_NE(s.state_id, id2);
  }
  // The prior reads state 0 (the start prior), states 1 and 3 and the landmarks state 2 saw.
  EXPECT_TRUE(w.InPrior(*w.states()[0]));
  EXPECT_TRUE(w.InPrior(*w.states()[1]));
  EXPECT_TRUE(w.InPrior(*w.states()[2]));
  EXPECT_FALSE(w.InPrior(*w.states()[3]));
  for (int k = 0; k < kPoints; ++k) {
    EXPECT_EQ(w.InPrior(*w.landmarks().at(k)), static_cast<bool>(kSeen[k] >> 2 & 1)) << k;
  }
  EXPECT_TRUE(scene.MarginalizeOldest(true).empty());
  ASSERT_EQ(w.states().size(), 3u);

  ExpectWindowPriorIsTheMarginal(w, kept, marginal);
}

TEST(SwfMarginalization, LandmarksAtTheirCurrentValuesStatesAtTheirFirstEstimates) {
  // first_estimate_landmarks false: the factors entering the second prior are linearized at the
  // first prior's x0 for its states and at the current values for its landmarks (which moved
  // in between), and the new prior's x0 for those landmarks is their current value; with true,
  // at the first prior's x0 for both. Checked against the same marginalization without first
  // estimates after the states alone were put back at their x0 by hand: the same inputs, so
  // the same prior to the last bit.
  for (const bool fej_landmarks : {true, false}) {
    Scene scene(DiagonalPrior()), by_hand(DiagonalPrior());
    std::map<const double*, std::vector<double>> x0_first;
    for (Scene* sc : {&scene, &by_hand}) {
      Window& w = sc->window;
      sc->MarginalizeOldest(true);
      for (const auto& s : w.states()) s->motion[0] += 0.05;
      for (const auto& [track, l] : w.landmarks()) l->inverse_depth[2] *= 1.1;
    }
    for (size_t k = 0; k < scene.window.prior()->variables().size(); ++k) {
      x0_first[scene.window.prior()->variables()[k].values] = scene.window.prior()->x0()[k];
    }
    Marginalized m = MarginalizeOldestKeepingLandmarks(&scene.window, true, fej_landmarks);
    ASSERT_NE(m.prior, nullptr);
    int landmarks = 0;
    for (size_t k = 0; k < m.prior->variables().size(); ++k) {
      const Variable& v = m.prior->variables()[k];
      const auto it = x0_first.find(v.values);
      if (it == x0_first.end() || v.is_pose || v.size != 3) continue;  // landmarks of both
      ++landmarks;
      const std::vector<double> now(v.values, v.values + v.size);
      EXPECT_EQ(m.prior->x0()[k], fej_landmarks ? it->second : now);
      EXPECT_NE(it->second, now);
    }
    EXPECT_GE(landmarks, 3);

    // By hand: the first prior's variables (states, and with fej_landmarks its landmarks too)
    // set to its x0, then no first estimates.
    const PriorFactor& p = *by_hand.window.prior();
    std::vector<std::pair<double*, std::vector<double>>> saved;
    for (size_t k = 0; k < p.variables().size(); ++k) {
      const Variable& v = p.variables()[k];
      if (!fej_landmarks && !v.is_pose && v.size == 3) continue;
      saved.emplace_back(v.values, std::vector<double>(v.values, v.values + v.size));
      std::copy(p.x0()[k].begin(), p.x0()[k].end(), v.values);
    }
    Marginalized h = MarginalizeOldestKeepingLandmarks(&by_hand.window, false);
    ASSERT_NE(h.prior, nullptr);
    ASSERT_EQ(h.prior->J().rows(), m.prior->J().rows());
    ASSERT_EQ(h.prior->J().cols(), m.prior->J().cols());
    EXPECT_EQ((h.prior->J() - m.prior->J()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((h.prior->r0() - m.prior->r0()).cwiseAbs().maxCoeff(), 0.0);
  }
}

/// N(x0) of `prior` (GaugeNullSpace) at its linearization point.
Eigen::MatrixXd NullSpace(const PriorFactor& prior, const Scene& scene) {
  return GaugeNullSpace(scene.window, prior.variables(), prior.x0());
}

/// The Jacobi scaling of the whole window's information (every factor, prior included, at the
/// current values), 1/sqrt(H_ii) per tangent dimension, by variable. Every variable of the
/// window is well observed by it, unlike by a prior alone: a landmark anchored in the state
/// that leaves has only bearing information in the new prior, its inverse-depth diagonal is
/// rounding noise (1e-34-1e-28 here, or exactly 0, as rounding falls), and scaling by that
/// noise would make any measure in scaled units rounding noise as well.
std::map<const double*, Eigen::VectorXd> WindowScaling(Window& window) {
  const std::vector<Variable> v = WindowVariables(window);
  NormalEquations all;
  EXPECT_TRUE(factors::BuildNormalEquations(window.AllFactors(), v, {}, &all));
  const Eigen::VectorXd d = factors::JacobiScaling(all.H);
  std::map<const double*, Eigen::VectorXd> by_variable;
  int offset = 0;
  for (const Variable& x : v) {
    by_variable[x.values] = d.segment(offset, x.TangentSize());
    offset += x.TangentSize();
  }
  return by_variable;
}

/// The largest information of the prior along a direction of span(N), relative to the prior's
/// largest eigenvalue, both in the units `scaling` gives each variable (WindowScaling, taken
/// before the prior was made), in which position, rotation, velocity and inverse depth are
/// comparable.
double InformationAlong(const PriorFactor& prior, const Eigen::MatrixXd& N,
                        const std::map<const double*, Eigen::VectorXd>& scaling) {
  const Eigen::MatrixXd H = prior.J().transpose() * prior.J();
  Eigen::VectorXd d(H.rows());
  int offset = 0;
  for (const Variable& v : prior.variables()) {
    d.segment(offset, v.TangentSize()) = scaling.at(v.values);
    offset += v.TangentSize();
  }
  const Eigen::MatrixXd Hs = d.asDiagonal() * H * d.asDiagonal();
  const Eigen::MatrixXd Ns = d.cwiseInverse().asDiagonal() * N;
  // Orthonormal basis Q of span(Ns); the largest eigenvalue of Q^T Hs Q.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Ns);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(Ns.rows(), Ns.cols());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> along(Q.transpose() * Hs * Q);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> all(Hs);
  return along.eigenvalues().maxCoeff() / all.eigenvalues().maxCoeff();
}

/// Moves every value of the window as a rough start's solve would: each pose by kMove x (1 cm,
/// 10 mrad) in a pattern, each velocity's x by up to kMove cm/s, each landmark's alpha by up to
/// kMove x 2e-3 and its inverse depth by kMove %.
void MoveEveryValue(double kMove, Window* window) {
  int k = 0;
  for (const auto& s : window->states()) {
    factors::PoseManifold().Plus(
        std::vector<double>(s->pose, s->pose + 7).data(),
        Eigen::Matrix<double, 6, 1>(kMove * 0.01 * std::sin(k + 1.0),
                                    kMove * 0.01 * std::cos(k + 2.0),
                                    kMove * 0.01 * std::sin(3.0 * k), kMove * 0.01 * std::cos(k),
                                    kMove * 0.01, -kMove * 0.01)
            .data(),
        s->pose);
    s->motion[0] += kMove * 0.01 * std::sin(2.0 * k);
    ++k;
  }
  for (const auto& [track, l] : window->landmarks()) {
    l->inverse_depth[0] += kMove * 2e-3 * std::sin(1.0 * track);
    l->inverse_depth[2] *= 1.0 + kMove * 0.01;
  }
}

/// The closed form of the null space at state s, columns (t_x, t_y, t_z, a), rows its tangent
/// (rotation, position, velocity, biases): rotation R^T e_z a, position t + e_z x T a, velocity
/// e_z x V a, biases 0.
Eigen::Matrix<double, 15, 4> StateGenerators(const State& s) {
  Eigen::Matrix<double, 15, 4> N = Eigen::Matrix<double, 15, 4>::Zero();
  const core::Pose g = factors::GetPose(s.pose);
  const Vec3 V = Eigen::Map<const Vec3>(s.motion);
  for (int k = 0; k < 3; ++k) N(3 + k, k) = 1.0;
  N.block<3, 1>(0, 3) = g.R.transpose() * Vec3::UnitZ();
  N.block<3, 1>(3, 3) = Vec3::UnitZ().cross(g.T);
  N.block<3, 1>(6, 3) = Vec3::UnitZ().cross(V);
  return N;
}

/// The start prior's information H0 with nothing along the null space of state 0 (position
/// and yaw): P H0 P with P the projector off N0, the generators at state 0.
Eigen::Matrix<double, 15, 15> StartPriorWithoutGauge() {
  Eigen::Matrix<double, 15, 15> H0 = DiagonalPrior();
  Scene probe(H0);
  const Eigen::Matrix<double, 15, 4> N0 = StateGenerators(*probe.window.states().front());
  const Eigen::Matrix<double, 15, 15> P = Eigen::Matrix<double, 15, 15>::Identity() -
                                          N0 * (N0.transpose() * N0).inverse() * N0.transpose();
  return P * H0 * P;
}

TEST(SwfMarginalization, FirstEstimatesGiveThePriorNoInformationAlongPositionAndYaw) {
  // The start prior has no information along global position and yaw (its information is
  // projected off the null space N0 of state 0). Every factor is invariant under a global
  // translation and a rotation about gravity, so its Jacobians at one point x annihilate N(x);
  // state 0 is marginalized, then every value moves (10 cm and 0.1 rad per pose, 10 % of the
  // inverse depth: a rough start's solve) and state 1 is marginalized. With first-estimate
  // Jacobians every factor entering the second prior is linearized at the first prior's x0 for
  // the variables in it, so the prior's information along N(x0) is zero up to rounding.
  //
  // Rounding's bound, in the window's Jacobi-scaled units (WindowScaling): the Schur complement
  // subtracts terms as large as the window's information (|H_ij| <= sqrt(H_ii H_jj), here up to
  // the IMU factors' 2.4e12 on a yaw whose prior keeps 1.5e2), each entry of H* is a sum of
  // n ~ 70 products, so its error is at most ~n u sqrt(H_ii H_jj), u = 1.1e-16: ~1e-14 once
  // scaled. PriorFactor::FromNormalEquations' eigen-decomposition adds ~u times its largest
  // eigenvalue. Against the prior's largest scaled eigenvalue (~0.5: a bearing the prior holds
  // as well as the window) that is ~2e-14; measured 3e-15 (-O3). The bound is 1e-12, 50 times
  // the estimate. (Scaled by the prior's own diagonal instead, as this test did first, the
  // same rounding read 3.6e-8 at -O3 and 4.6e-6 in the -O2 sanitizer build: u x 2.4e12 / 1.5e2
  // = 2e-6 on the yaw, and the landmarks' inverse depths, unobserved by the prior, were scaled
  // by rounding noise.)
  //
  // Linearized at the moved values instead, the pieces' null spaces disagree and the prior
  // gains information along N, of second order in the move (measured 1.1e-11, 9.3e-11,
  // 8.3e-10 for moves 1, 3 and 10 times these): the test requires > 1e-10 (100 times the
  // bound, 8 times under the measured gain), so that it tells the two apart far above rounding.
  constexpr double kMove = 10.0;  // the move, in units of ~1 cm / 10 mrad / 1 % (the comment)
  const Eigen::Matrix<double, 15, 15> H0 = StartPriorWithoutGauge();
  double first[2], gained[2];
  for (const bool fej : {true, false}) {
    Scene scene(H0);
    std::map<const double*, Eigen::VectorXd> scaling = WindowScaling(scene.window);
    scene.MarginalizeOldest(fej);
    // One linearization point so far, either way.
    first[fej ? 0 : 1] =
        InformationAlong(*scene.window.prior(), NullSpace(*scene.window.prior(), scene), scaling);
    MoveEveryValue(kMove, &scene.window);
    scaling = WindowScaling(scene.window);
    scene.MarginalizeOldest(fej);
    gained[fej ? 0 : 1] =
        InformationAlong(*scene.window.prior(), NullSpace(*scene.window.prior(), scene), scaling);
  }
  EXPECT_LT(first[0], 1e-12) << "one linearization point, with first estimates";
  EXPECT_LT(first[1], 1e-12) << "one linearization point, at the current values";
  EXPECT_LT(gained[0], 1e-12) << "with first estimates";
  EXPECT_GT(gained[1], 1e-10) << "at the moved values";
}

TEST(SwfMarginalization, TheTransportedPriorGainsNoInformationAlongPositionAndYaw) {
  // First-estimate Jacobians for the states only (first_estimate_landmarks false): the second
  // marginalization takes the landmarks at their moved values, where the first prior's
  // Jacobian no longer annihilates the null space (marginalization.h, "Transporting the
  // prior's null space"). Transported, the prior holds along N(x_lin) what it held along
  // N(x0), rounding here (the previous test's 1e-12, same scene and scaling); as it is, it
  // gains information of the order of the landmarks' move squared (measured below; required
  // > 1e-10 as in the previous test).
  constexpr double kMove = 10.0;
  const Eigen::Matrix<double, 15, 15> H0 = StartPriorWithoutGauge();
  double gained[2];
  for (const bool transport : {true, false}) {
    Scene scene(H0);
    scene.MarginalizeOldest(true, false, transport);
    MoveEveryValue(kMove, &scene.window);
    const std::map<const double*, Eigen::VectorXd> scaling = WindowScaling(scene.window);
    scene.MarginalizeOldest(true, false, transport);
    gained[transport ? 0 : 1] =
        InformationAlong(*scene.window.prior(), NullSpace(*scene.window.prior(), scene), scaling);
  }
  std::printf("information along the null space: transported %.3g, as it is %.3g\n", gained[0],
              gained[1]);
  EXPECT_LT(gained[0], 1e-12) << "transported";
  EXPECT_GT(gained[1], 1e-10) << "as it is";
}

TEST(SwfMarginalization, TheGaugeNullSpaceAtAStateIsTheGenerators) {
  // GaugeNullSpace by central differences against the closed form at one state
  // (StateGenerators), to the differences' O(eps^2) error.
  Scene scene(DiagonalPrior());
  State& s = *scene.window.states()[2];
  const std::vector<Variable> v = {s.PoseVariable(), s.MotionVariable()};
  const std::vector<std::vector<double>> x = {std::vector<double>(s.pose, s.pose + 7),
                                              std::vector<double>(s.motion, s.motion + 9)};
  const Eigen::MatrixXd N = GaugeNullSpace(scene.window, v, x);
  const Eigen::MatrixXd expected = StateGenerators(s);
  EXPECT_LT((N - expected).cwiseAbs().maxCoeff(), 1e-8) << N << "\n\n" << expected;
}

}  // namespace
}  // namespace viomc::estimators::swf
