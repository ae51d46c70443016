#include "simulation/corruption.h"

#include <cmath>
#include <numeric>

namespace viomc::simulation {

const core::OptionTable<CorruptionOptions>& CorruptionOptions::Table() {
  using core::InRange;
  using O = CorruptionOptions;
  static const core::OptionTable<CorruptionOptions> table = {
      {"sigma-px", &O::sigma_px, InRange(0.0, 100.0), "Gaussian pixel noise std sigma_p, px"},
      {"drift-px", &O::drift_px, InRange(0.0, 100.0),
       "per-frame track drift std sigma_b, px/frame"},
      {"attribution", &O::attribution, InRange(0.0, 1.0),
       "fraction eta of tracked features misattributed per frame, 0..1"},
  };
  return table;
}

bool CorruptionOptions::IsValid(std::string* why) const {
  return core::CheckOptions(Table(), *this, why);
}

void PixelNoise::Apply(core::FeatureFrame* frame) {
  for (auto& f : frame->features) {
    const double du = rng_.Normal(), dv = rng_.Normal();
    f.uv += sigma_px_ * core::Vec2(du, dv);
  }
}

void PixelDrift::Apply(core::FeatureFrame* frame) {
  std::unordered_map<int64_t, core::Vec2> next;
  next.reserve(frame->features.size());
  for (auto& f : frame->features) {
    core::Vec2 b = core::Vec2::Zero();
    const auto it = bias_of_track_.find(f.track_id);
    if (it != bias_of_track_.end()) {
      const double du = rng_.Normal(), dv = rng_.Normal();
      b = it->second + drift_px_ * core::Vec2(du, dv);
    }
    next.emplace(f.track_id, b);
    f.uv += b;
  }
  bias_of_track_.swap(next);
}

void Attribution::Apply(core::FeatureFrame* frame) {
  const size_t n = frame->features.size();
  size_t m = static_cast<size_t>(std::llround(eta_ * static_cast<double>(n)));
  if (m == 1) m = 2;
  if (m < 2 || n < 2) return;
  m = std::min(m, n);
  // The first m entries of a partial Fisher-Yates shuffle are a uniform random m-subset in a
  // uniform random order; shifting the measurements one place along that order is an m-cycle.
  std::vector<size_t> index(n);
  std::iota(index.begin(), index.end(), size_t{0});
  for (size_t i = 0; i < m; ++i) std::swap(index[i], index[i + rng_.Below(n - i)]);
  const core::Vec2 first = frame->features[index[0]].uv;
  for (size_t i = 0; i + 1 < m; ++i) {
    frame->features[index[i]].uv = frame->features[index[i + 1]].uv;
  }
  frame->features[index[m - 1]].uv = first;
}

TrackCorruptor::TrackCorruptor(const CorruptionOptions& options, uint64_t seed, uint64_t setting,
                               uint64_t trial) {
  using core::RandomStream;
  if (options.drift_px > 0.0) {
    components_.push_back(std::make_unique<PixelDrift>(
        options.drift_px, RandomStream(seed, "pixel_drift", setting, trial)));
  }
  if (options.sigma_px > 0.0) {
    components_.push_back(std::make_unique<PixelNoise>(
        options.sigma_px, RandomStream(seed, "pixel_noise", setting, trial)));
  }
  if (options.attribution > 0.0) {
    components_.push_back(std::make_unique<Attribution>(
        options.attribution, RandomStream(seed, "attribution", setting, trial)));
  }
}

void TrackCorruptor::Apply(core::FeatureFrame* frame) {
  for (auto& c : components_) c->Apply(frame);
}

}  // namespace viomc::simulation
