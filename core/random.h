/// Seeded random streams: every random draw in viomc comes from one of these.
///
/// A stream is named and derived from (master_seed, stream_name, setting, trial) by
///   h0   = FNV-1a-64(stream_name)
///   seed = SplitMix64(SplitMix64(SplitMix64(master_seed ^ h0) ^ setting) ^ trial)
/// (SplitMix64 is Steele, Lea & Flood's finalizer, 0x9E3779B97F4A7C15 increment), so one trial of
/// one setting can be replayed alone, and no draw depends on the thread or shard that runs it.
/// The distributions are written here rather than taken from <random>, whose normal and integer
/// distributions are implementation-defined: the same seed gives the same numbers everywhere.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace viomc::core {

/// SplitMix64 finalizer of x + 0x9E3779B97F4A7C15: a bijective 64-bit mix.
uint64_t SplitMix64(uint64_t x);

/// FNV-1a 64-bit hash of a name.
uint64_t Fnv1a64(std::string_view text);

/// The seed of stream `stream_name` for (master_seed, setting, trial); see the file comment.
uint64_t DeriveSeed(uint64_t master_seed, std::string_view stream_name, uint64_t setting = 0,
                    uint64_t trial = 0);

/// A reproducible random stream on std::mt19937_64 with portable distributions.
class RandomStream {
 public:
  explicit RandomStream(uint64_t seed) : engine_(seed) {}
  RandomStream(uint64_t master_seed, std::string_view stream_name, uint64_t setting = 0,
               uint64_t trial = 0)
      : engine_(DeriveSeed(master_seed, stream_name, setting, trial)) {}

  /// Uniform in [0, 1) with 53 random bits.
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal N(0, 1) by Marsaglia's polar method; its second value serves the next call.
  double Normal();
  /// Uniform integer in [0, n), n >= 1, without modulo bias (rejection).
  uint64_t Below(uint64_t n);
  /// Fisher-Yates shuffle of v in place.
  template <typename T>
  void Shuffle(std::vector<T>* v) {
    for (size_t i = v->size(); i > 1; --i) std::swap((*v)[i - 1], (*v)[Below(i)]);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace viomc::core
