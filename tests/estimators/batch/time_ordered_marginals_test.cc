/// The time-ordered elimination against the dense inverse of the same information matrix.
#include "estimators/batch/time_ordered_marginals.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "core/random.h"

namespace viomc::estimators::batch {
namespace {

/// A random trajectory problem: chain terms between consecutive states (30x30 PSD, plus a prior
/// on x_0) and 2-row sightings of points seen over random spans; its dense information too.
struct RandomProblem {
  int frames = 12;
  std::vector<std::pair<int, int>> spans;
  std::vector<FrameTerms> terms;
  Eigen::MatrixXd H;

  explicit RandomProblem(uint64_t seed) {
    core::RandomStream rng(seed);
    const int points = 9;
    for (int j = 0; j < points; ++j) {
      const int a = static_cast<int>(rng.Uniform(0, frames - 1.01));
      const int b = std::min(frames - 1, a + 1 + static_cast<int>(rng.Uniform(0, 6)));
      spans.emplace_back(a, b);
    }
    const int n = kStateDim * frames + 3 * points;
    H = Eigen::MatrixXd::Zero(n, n);
    terms.resize(frames);
    auto random = [&](int rows, int cols) {
      Eigen::MatrixXd M(rows, cols);
      for (int i = 0; i < rows; ++i) {
        for (int c = 0; c < cols; ++c) M(i, c) = rng.Normal();
      }
      return M;
    };
    for (int k = 0; k < frames; ++k) {
      FrameTerms& t = terms[k];
      const int states = k == 0 ? 1 : 2;
      t.first_state = k == 0 ? 0 : k - 1;
      const Eigen::MatrixXd J = random(kStateDim * states, kStateDim * states);
      t.states_information = J.transpose() * J;
      H.block(kStateDim * t.first_state, kStateDim * t.first_state, kStateDim * states,
              kStateDim * states) += t.states_information;
      for (int j = 0; j < points; ++j) {
        if (k < spans[j].first || k > spans[j].second) continue;
        if (k != spans[j].first && k != spans[j].second && rng.Uniform(0, 1) < 0.3) continue;
        PointTerm p;
        p.point = j;
        p.d_r_d_pose = random(2, 6);
        p.d_r_d_point = random(2, 3);
        p.weight = rng.Uniform(0.5, 1.0);
        Eigen::MatrixXd Jp = Eigen::MatrixXd::Zero(2, n);
        Jp.block(0, kStateDim * k, 2, 6) = p.d_r_d_pose;
        Jp.block(0, kStateDim * frames + 3 * j, 2, 3) = p.d_r_d_point;
        H += p.weight * Jp.transpose() * Jp;
        t.points.push_back(p);
      }
    }
  }

  MarginalsResult Run(const std::vector<int>& filter, bool smooth) const {
    return Marginals(
        frames, spans, [&](int k, FrameTerms* t) { *t = terms[k]; }, filter, smooth);
  }
};

TEST(TimeOrderedMarginals, SmoothedBlocksAreThoseOfTheDenseInverse) {
  for (uint64_t seed : {1, 2, 3}) {
    const RandomProblem p(seed);
    const MarginalsResult m = p.Run({}, true);
    ASSERT_TRUE(m.ok);
    const Eigen::MatrixXd C = p.H.inverse();
    for (int k = 0; k < p.frames; ++k) {
      const Eigen::MatrixXd expected = C.block(kStateDim * k, kStateDim * k, kStateDim, kStateDim);
      // Well-conditioned random blocks: both are inverses to ~1e-12 relative.
      EXPECT_LT((m.smoothed[k] - expected).norm(), 1e-9 * expected.norm())
          << "seed " << seed << ", frame " << k;
    }
  }
}

TEST(TimeOrderedMarginals, FilteredBlocksAreThoseOfTheTruncatedProblem) {
  const RandomProblem p(4);
  const std::vector<int> filter = {0, 3, 7, 11};
  const MarginalsResult m = p.Run(filter, false);
  ASSERT_TRUE(m.ok);
  ASSERT_EQ(m.filtered.size(), filter.size());
  for (size_t i = 0; i < filter.size(); ++i) {
    const int k = filter[i];
    // The truncated problem: the terms of frames 0..k (states after k and points not seen yet
    // get no information and drop out).
    const int n_states = kStateDim * (k + 1);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p.H.rows(), p.H.cols());
    for (int f = 0; f <= k; ++f) {
      const FrameTerms& t = p.terms[f];
      const int s = static_cast<int>(t.states_information.rows());
      H.block(kStateDim * t.first_state, kStateDim * t.first_state, s, s) += t.states_information;
      for (const PointTerm& q : t.points) {
        Eigen::MatrixXd Jp = Eigen::MatrixXd::Zero(2, p.H.cols());
        Jp.block(0, kStateDim * f, 2, 6) = q.d_r_d_pose;
        Jp.block(0, kStateDim * p.frames + 3 * q.point, 2, 3) = q.d_r_d_point;
        H += q.weight * Jp.transpose() * Jp;
      }
    }
    // Points eliminated one by one with the pseudo-inverse of their 3x3 blocks (a point seen once
    // has a rank-2 block whose null direction no state couples to), then the states inverted.
    const int ns = kStateDim * p.frames;
    Eigen::MatrixXd S = H.topLeftCorner(ns, ns);
    for (size_t j = 0; j < p.spans.size(); ++j) {
      if (p.spans[j].first > k) continue;
      const int o = ns + 3 * static_cast<int>(j);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(H.block<3, 3>(o, o));
      Eigen::Vector3d inv = Eigen::Vector3d::Zero();
      for (int c = 0; c < 3; ++c) {
        if (eig.eigenvalues()(c) > 1e-10 * eig.eigenvalues().maxCoeff()) {
          inv(c) = 1.0 / eig.eigenvalues()(c);
        }
      }
      const Eigen::Matrix3d pinv =
          eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
      S -= H.block(0, o, ns, 3) * pinv * H.block(o, 0, 3, ns);
    }
    const Eigen::MatrixXd C = S.topLeftCorner(n_states, n_states).inverse();
    const Eigen::MatrixXd expected = C.block(kStateDim * k, kStateDim * k, kStateDim, kStateDim);
    EXPECT_LT((m.filtered[i] - expected).norm(), 1e-9 * expected.norm()) << "frame " << k;
  }
}

}  // namespace
}  // namespace viomc::estimators::batch
