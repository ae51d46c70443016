/// Time in viomc: int64 nanoseconds in data, double seconds in math (docs/design.md section 2).
#pragma once

#include <cmath>
#include <cstdint>

namespace viomc::core {

/// Nanoseconds per second.
constexpr int64_t kNsPerSecond = 1'000'000'000;
/// The IMU period: tick k is at k * kImuPeriodNs (400 Hz).
constexpr int64_t kImuPeriodNs = 2'500'000;
/// Camera frames fall on every kImuTicksPerFrame-th IMU tick (25 Hz on 400 Hz).
constexpr int64_t kImuTicksPerFrame = 16;
/// The camera frame period: frame f is at f * kFramePeriodNs (40 ms).
constexpr int64_t kFramePeriodNs = kImuTicksPerFrame * kImuPeriodNs;

/// Nanoseconds to seconds.
inline double ToSeconds(int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }

/// Seconds to nanoseconds, rounded to the nearest nanosecond.
inline int64_t ToNanoseconds(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e9)); }

}  // namespace viomc::core
