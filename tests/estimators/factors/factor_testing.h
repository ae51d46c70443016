/// Helpers of the factor tests: random poses, and ceres::GradientChecker on a cost function.
#pragma once

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "core/random.h"
#include "core/so3.h"
#include "estimators/factors/pose_manifold.h"
#include "tests/testing/random_values.h"

namespace viomc::estimators::factors {

/// A random 7-number pose block.
inline std::array<double, 7> RandomPose(core::RandomStream* rng) {
  std::array<double, 7> x;
  SetPose(core::Exp(testing::RandomVec3(rng, 1.5)), testing::RandomVec3(rng, 2.0), x.data());
  return x;
}

/// Probes a cost function; manifolds has one entry per parameter block (nullptr: Euclidean).
inline ::testing::AssertionResult GradientsAgree(
    const ceres::CostFunction& cost, const std::vector<const ceres::Manifold*>& manifolds,
    const std::vector<const double*>& parameters, double relative_precision) {
  // GradientChecker differentiates by Ridders' method; its default first step (32 x 1e-2 of each
  // parameter) can move a point behind a camera, where the pixel residuals are undefined.
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-4;
  ceres::GradientChecker checker(&cost, &manifolds, numeric);
  // ProbeResults holds Eigen matrices that Ceres allocates with plain malloc, while this build's
  // Eigen (AVX, or AddressSanitizer) frees with its own aligned free: destroying them here would
  // free them the wrong way (CMakeLists.txt). So the probe keeps its results inside Ceres, and
  // only when it fails does a second probe fill a ProbeResults for the log, which is then
  // deliberately never destroyed.
  if (checker.Probe(parameters.data(), relative_precision, nullptr)) {
    return ::testing::AssertionSuccess();
  }
  auto* results = new ceres::GradientChecker::ProbeResults;  // not deleted, see above
  checker.Probe(parameters.data(), relative_precision, results);
  return ::testing::AssertionFailure() << results->error_log;
}

}  // namespace viomc::estimators::factors
