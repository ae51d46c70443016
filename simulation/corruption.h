/// The three corruptions of the feature tracks (docs/design.md section 4), each its own component
/// and its own random stream, so enabling one never shifts the draws of another.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/option_table.h"
#include "core/random.h"
#include "core/types.h"

namespace viomc::simulation {

/// How the tracks of one trial are corrupted; all zero means perfect tracks.
struct CorruptionOptions {
  double sigma_px = 0.0;     ///< white pixel noise std sigma_p, px, [0, 100]
  double drift_px = 0.0;     ///< per-frame drift step std sigma_b, px/frame, [0, 100]
  double attribution = 0.0;  ///< fraction eta of tracked features misattributed per frame, [0, 1]

  /// The command-line options' names, fields, ranges and help (corruption.cc).
  static const core::OptionTable<CorruptionOptions>& Table();
  /// True when every field is in range; otherwise says why.
  bool IsValid(std::string* why) const;
};

/// One corruption applied to each frame in time order.
class TrackCorruption {
 public:
  virtual ~TrackCorruption() = default;
  /// Corrupts the measurements of one frame in place.
  virtual void Apply(core::FeatureFrame* frame) = 0;
};

/// Gaussian noise: u, v += N(0, sigma_p^2), independently per frame.
class PixelNoise final : public TrackCorruption {
 public:
  PixelNoise(double sigma_px, core::RandomStream rng) : sigma_px_(sigma_px), rng_(rng) {}
  void Apply(core::FeatureFrame* frame) override;

 private:
  double sigma_px_;
  core::RandomStream rng_;
};

/// Drift: each track carries b_j, zero in the frame the track starts; every later frame
/// b_j += N(0, sigma_b^2) per axis; the measurement is pi(X_c) + b_j.
class PixelDrift final : public TrackCorruption {
 public:
  PixelDrift(double drift_px, core::RandomStream rng) : drift_px_(drift_px), rng_(rng) {}
  void Apply(core::FeatureFrame* frame) override;

 private:
  double drift_px_;
  core::RandomStream rng_;
  std::unordered_map<int64_t, core::Vec2> bias_of_track_;  // tracks of the previous frame
};

/// Attribution errors: m = round(eta n) of the n tracked features (2 when it rounds to 1) are
/// chosen uniformly at random each frame and their measurements moved along a random m-cycle, a
/// derangement: no chosen feature keeps its own pixel. Track ids stay as they were.
class Attribution final : public TrackCorruption {
 public:
  Attribution(double eta, core::RandomStream rng) : eta_(eta), rng_(rng) {}
  void Apply(core::FeatureFrame* frame) override;

 private:
  double eta_;
  core::RandomStream rng_;
};

/// The corruptions of one trial in their fixed order: drift, then noise, then attribution (which
/// moves whole corrupted measurements). Streams: "pixel_drift", "pixel_noise", "attribution" of
/// (seed, setting, trial). Components whose parameter is zero are left out.
class TrackCorruptor {
 public:
  TrackCorruptor(const CorruptionOptions& options, uint64_t seed, uint64_t setting, uint64_t trial);
  /// Applies every enabled component to one frame; frames must come in time order.
  void Apply(core::FeatureFrame* frame);

 private:
  std::vector<std::unique_ptr<TrackCorruption>> components_;
};

}  // namespace viomc::simulation
