#include "experiments/sweep_presets.h"

#include "core/errors.h"
#include "core/text_io.h"

namespace viomc::experiments {
namespace {

std::string Number(double v) {
  std::string s;
  core::AppendNumber(&s, v);
  return s;
}

SweepSetting Setting(int index, std::string name, std::string experiment, double sigma,
                     double drift, double eta, double assumed) {
  SweepSetting s;
  s.index = index;
  s.name = std::move(name);
  s.experiment = std::move(experiment);
  s.sigma_px = sigma;
  s.drift_px = drift;
  s.attribution = eta;
  s.assumed_sigma_px = assumed;
  return s;
}

/// The 41 settings of the paper, in their index order.
std::vector<SweepSetting> PaperSettings() {
  std::vector<SweepSetting> all;
  for (int i = 0; i < 10; ++i) {  // noise: sigma_p = 0.25 .. 2.5, assumed = sigma_p
    const double p = 0.25 * (i + 1);
    all.push_back(Setting(i, "noise-p" + Number(p), "noise", p, 0, 0, p));
  }
  for (int i = 0; i < 10; ++i) {  // noise-inflated: assumed = sigma_p + 0.25
    const double p = 0.25 * (i + 1);
    all.push_back(Setting(10 + i, "inflated-p" + Number(p), "noise-inflated", p, 0, 0, p + 0.25));
  }
  const double drifts[6] = {0.001, 0.005, 0.01, 0.05, 0.1, 0.5};
  const double assumed[2] = {0.5, 1.0};
  for (int i = 0; i < 6; ++i) {  // drift x assumed, no white noise
    for (int j = 0; j < 2; ++j) {
      all.push_back(Setting(20 + 2 * i + j,
                            "drift-b" + Number(drifts[i]) + "-a" + Number(assumed[j]), "drift", 0,
                            drifts[i], 0, assumed[j]));
    }
  }
  const double etas_percent[9] = {0, 1, 2.5, 5, 7.5, 10, 20, 30, 40};
  for (int i = 0; i < 9; ++i) {  // attribution, no white noise, assumed 0.5
    all.push_back(Setting(32 + i, "attribution-e" + Number(etas_percent[i]), "attribution", 0, 0,
                          etas_percent[i] / 100.0, 0.5));
  }
  return all;
}

std::vector<SweepSetting> Pick(const std::vector<SweepSetting>& all, std::vector<int> indices) {
  std::vector<SweepSetting> out;
  for (int i : indices) out.push_back(all[i]);
  return out;
}

}  // namespace

std::vector<std::string> ExperimentNames() {
  return {"noise", "noise-inflated", "drift", "attribution"};
}

std::vector<std::string> PresetNames() {
  return {"paper", "quick", "noise", "noise-inflated", "drift", "attribution", "tiny"};
}

SweepPreset MakePreset(const std::string& name) {
  const std::vector<SweepSetting> all = PaperSettings();
  SweepPreset p;
  p.name = name;
  if (name == "paper") {
    p.settings = all;
    p.description = "all four experiments of the paper (41 settings), 100 trials of 80 s";
  } else if (name == "noise") {
    p.settings = Pick(all, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
    p.description = "sigma_p = 0.25 .. 2.5 px, assumed = sigma_p";
  } else if (name == "noise-inflated") {
    p.settings = Pick(all, {10, 11, 12, 13, 14, 15, 16, 17, 18, 19});
    p.description = "sigma_p = 0.25 .. 2.5 px, assumed = sigma_p + 0.25";
  } else if (name == "drift") {
    p.settings = Pick(all, {20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31});
    p.description = "sigma_b = 0.001 .. 0.5 px/frame x assumed 0.5, 1 px; no white noise";
  } else if (name == "attribution") {
    p.settings = Pick(all, {32, 33, 34, 35, 36, 37, 38, 39, 40});
    p.description = "eta = 0 .. 40 %, no white noise, assumed 0.5 px";
  } else if (name == "quick") {
    // Two noise levels, one inflated, two drifts, three attribution rates: 8 settings x 6 trials
    // of 15 s (not the paper's 80 s) so both estimators fit in minutes on 2 cores (measured:
    // an EKF trial of 15 s takes ~1.3 s, the smoother's ~5 s).
    p.settings = Pick(all, {1, 7, 13, 24, 29, 32, 35, 38});
    p.default_trials = 6;
    p.default_duration_s = 15.0;
    p.description = "the README demo: 8 settings of all four experiments, 6 trials of 15 s";
  } else if (name == "tiny") {
    p.settings = {Setting(100, "tiny-noise-p1", "noise", 1.0, 0, 0, 1.0),
                  Setting(101, "tiny-drift-b0.05-a0.5", "drift", 0, 0.05, 0, 0.5),
                  Setting(102, "tiny-attribution-e10", "attribution", 0, 0, 0.10, 0.5)};
    p.default_trials = 3;
    p.default_duration_s = 4.0;
    p.description = "for tests: 3 settings, 3 trials of 4 s";
  } else {
    std::string valid;
    for (const std::string& n : PresetNames()) valid += (valid.empty() ? "" : ", ") + n;
    throw core::InvalidInput("--preset: unknown preset '" + name + "' (valid: " + valid + ")");
  }
  return p;
}

}  // namespace viomc::experiments
