/// `viomc simulate`: the world and one trial's sensors, written as a scenario folder.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <utility>

#include "core/text_io.h"
#include "core/time.h"
#include "core/tum_io.h"
#include "evaluation/excitation.h"
#include "experiments/cli/command_line.h"
#include "experiments/cli/scenario_options.h"
#include "simulation/pose_spline.h"
#include "simulation/scenario.h"
#include "simulation/scenario_io.h"

namespace viomc::experiments {
namespace {

using core::Vec3;

/// min / median / max of integer counts, as text.
std::string Spread(std::vector<int> v) {
  if (v.empty()) return "-";
  std::sort(v.begin(), v.end());
  std::ostringstream out;
  out << v.front() << " / " << v[v.size() / 2] << " / " << v.back();
  return out.str();
}

std::string Summary(const simulation::World& world, const simulation::TrialData& trial,
                    const evaluation::ExcitationReport& excitation, const std::string& from_file) {
  std::vector<int> per_frame;
  std::map<int64_t, int> lifetime;  // frames each track lives
  for (const auto& f : world.frames) {
    per_frame.push_back(static_cast<int>(f.observations.size()));
    for (const auto& o : f.observations) ++lifetime[o.track_id];
  }
  std::vector<int> lifetimes;
  for (const auto& [id, n] : lifetime) lifetimes.push_back(n);
  Vec3 lo = Vec3::Constant(1e300), hi = -lo, vlo = lo, vhi = hi;
  for (const auto& s : world.trajectory) {
    lo = lo.cwiseMin(s.T_sb);
    hi = hi.cwiseMax(s.T_sb);
    vlo = vlo.cwiseMin(s.V_sb);
    vhi = vhi.cwiseMax(s.V_sb);
  }
  char line[512];
  std::ostringstream out;
  const auto& t = world.options.trajectory;
  std::snprintf(line, sizeof(line),
                "world seed %llu: %.3f s, path length %.2f m, %zu IMU samples, %zu frames\n",
                static_cast<unsigned long long>(world.options.world_seed), t.duration_s,
                simulation::PathLength(world.trajectory), trial.imu.samples.size(),
                world.frames.size());
  out << line;
  if (!from_file.empty()) {
    const auto& box = world.options.points;
    std::snprintf(line, sizeof(line),
                  "trajectory from %s\nposition  [%.2f, %.2f, %.2f] .. [%.2f, %.2f, %.2f] m, "
                  "velocity [%.2f, %.2f, %.2f] .. [%.2f, %.2f, %.2f] m/s\npoint box [%.2f, %.2f, "
                  "%.2f] .. [%.2f, %.2f, %.2f] m\n",
                  from_file.c_str(), lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z(), vlo.x(),
                  vlo.y(), vlo.z(), vhi.x(), vhi.y(), vhi.z(), box.box_min.x(), box.box_min.y(),
                  box.box_min.z(), box.box_max.x(), box.box_max.y(), box.box_max.z());
    out << line;
  } else {
  std::snprintf(line, sizeof(line),
                "position  [%.2f, %.2f, %.2f] .. [%.2f, %.2f, %.2f] m (bounds [%g, %g, %g] .. "
                "[%g, %g, %g])\n",
                lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z(), t.position_min.x(),
                t.position_min.y(), t.position_min.z(), t.position_max.x(), t.position_max.y(),
                t.position_max.z());
  out << line;
  std::snprintf(line, sizeof(line),
                "velocity  [%.2f, %.2f, %.2f] .. [%.2f, %.2f, %.2f] m/s (bounds [%g, %g, %g] .. "
                "[%g, %g, %g])\n",
                vlo.x(), vlo.y(), vlo.z(), vhi.x(), vhi.y(), vhi.z(), t.velocity_min.x(),
                t.velocity_min.y(), t.velocity_min.z(), t.velocity_max.x(), t.velocity_max.y(),
                t.velocity_max.z());
  out << line;
  }
  out << "tracked features per frame (min / median / max): " << Spread(per_frame) << "\n";
  out << "tracks: " << lifetimes.size()
      << ", lifetime in frames (min / median / max): " << Spread(lifetimes) << "\n";
  out << excitation.BriefReport();
  return out.str();
}

}  // namespace

int RunSimulate(const std::vector<std::string>& args) {
  simulation::WorldOptions world_options;
  simulation::TrialOptions trial_options;
  std::string out_dir, world_seed, seed, trajectory_file, trajectory_format = "auto";
  simulation::SplineTrajectoryOptions spline_options;
  double window_s = 2.0, hop_s = 1.0;
  bool noise_free = false;
  po::options_description desc("viomc simulate");
  auto add = desc.add_options();
  add("out", po::value(&out_dir), "scenario folder to create (must not hold files)");
  add("seed", po::value(&seed)->default_value("0"),
      "trial seed: IMU noise and bias, track corruptions (integer >= 0)");
  add("window", po::value(&window_s)->default_value(window_s),
      "sliding window of the excitation figures, s");
  add("hop", po::value(&hop_s)->default_value(hop_s), "spacing of the windows' starts, s");
  add("noise-free", po::bool_switch(&noise_free),
      "write the world's noise-free IMU and tracks (no IMU noise or bias, no corruption), the "
      "folder `viomc run|sweep --scenario` takes; imu.yaml still holds the densities, the noise "
      "a trial on the folder adds");
  add("trajectory", po::value(&trajectory_file),
      "pose file (TUM or EuRoC ground-truth CSV) to fly instead of the Brownian trajectory");
  add("trajectory-format", po::value(&trajectory_format)->default_value(trajectory_format),
      "--trajectory: auto, tum or euroc");
  AddTableOptions(&desc, &spline_options);
  AddWorldOptions(&desc, &world_options, &world_seed);
  AddTrialOptions(&desc, &trial_options);
  po::variables_map vm;
  if (!ParseCommandLine(args,
                        "usage: viomc simulate --out DIR [--world-seed S] [--duration SEC] "
                        "[--sigma-px P --drift-px B --attribution ETA --seed N]",
                        desc, &vm)) {
    return 0;
  }
  Require(!out_dir.empty(), "out", "is required");
  FinishWorldOptions(world_seed, &world_options);
  FinishTrialOptions(trial_options);
  if (noise_free) {
    for (const auto& option : simulation::CorruptionOptions::Table()) {
      Require(vm[option.name].defaulted(), option.name,
              "corrupts the tracks; --noise-free writes them without corruption");
    }
  }
  simulation::TrialKey key;
  key.seed = ParseSeed(seed, "seed");
  std::string why;
  if (!spline_options.IsValid(&why)) throw core::InvalidInput("--" + why);
  core::PoseFileFormat pose_format = core::PoseFileFormat::kAuto;
  Require(core::ParsePoseFileFormat(trajectory_format, &pose_format), "trajectory-format",
          "unknown format '" + trajectory_format + "' (valid: auto, tum, euroc)");
  std::vector<simulation::TrajectorySample> samples;
  if (!trajectory_file.empty()) {
    Require(vm["duration"].defaulted(), "duration",
            "is the Brownian trajectory's; with --trajectory use --keep-duration");
    const std::vector<core::StampedPose> poses = core::ReadPoses(trajectory_file, pose_format);
    spline_options.gravity_s = world_options.trajectory.gravity_s;
    const double spacing = spline_options.knot_spacing_s > 0.0 ? spline_options.knot_spacing_s
                                                                : simulation::MedianSpacing(poses);
    try {
      samples = simulation::SampleSplineTrajectory(simulation::PoseSpline::Through(poses, spacing),
                                                   spline_options);
    } catch (const core::InvalidInput& e) {
      throw core::InvalidInput(trajectory_file + ": " + e.what());
    }
    simulation::FitPointCloudBox(samples, spline_options.cloud_margin_m, &world_options.points);
    world_options.trajectory.duration_s = core::ToSeconds(samples.back().t_ns);
  }
  if (vm["window"].defaulted()) window_s = std::min(window_s, world_options.trajectory.duration_s);
  Require(window_s > 0.0 && window_s <= world_options.trajectory.duration_s, "window",
          "must be in (0, duration]");
  Require(hop_s > 0.0, "hop", "must be > 0");
  OutputFolder out(out_dir, "out");

  const simulation::World world =
      samples.empty() ? simulation::MakeWorld(world_options)
                      : simulation::MakeWorldOnTrajectory(world_options, std::move(samples));
  simulation::TrialOptions written = trial_options;
  if (noise_free) {  // zero densities draw nothing: imu.csv is the true IMU bit for bit
    written.imu = {0.0, 0.0, 0.0, 0.0};
    written.corruption = {};
  }
  const simulation::TrialData trial = simulation::MakeTrial(world, written, key);
  const evaluation::ExcitationReport excitation = evaluation::AnalyzeExcitation(
      evaluation::SignalsFromGroundTruth(simulation::GroundTruth(world, trial.imu)), window_s,
      hop_s);
  simulation::WriteScenario(out.staging(), world, trial, trial_options);
  core::WriteFileAtomic(out.staging() + "/excitation.json", excitation.ToJson());
  out.Commit();
  std::cout << Summary(world, trial, excitation, trajectory_file);
  if (noise_free) std::cout << "noise-free IMU and tracks (what run and sweep --scenario take)\n";
  std::cout << "scenario written to " << out_dir << "\n";
  return 0;
}

}  // namespace viomc::experiments
