/// Random test values drawn from a seeded core::RandomStream.
#pragma once

#include "core/random.h"
#include "core/so3.h"

namespace viomc::testing {

/// A 3-vector of independent N(0, scale^2) coordinates.
inline core::Vec3 RandomVec3(core::RandomStream* rng, double scale) {
  return scale * core::Vec3(rng->Normal(), rng->Normal(), rng->Normal());
}

}  // namespace viomc::testing
