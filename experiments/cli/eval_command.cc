/// `viomc eval`: ATE, RPE, scale factor and Sim(3) scale of an estimate pose file against a
/// ground-truth one (TUM or EuRoC ground-truth CSV), with evo's definitions
/// (evaluation/trajectory_metrics.h).
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/tum_io.h"
#include "evaluation/trajectory_metrics.h"
#include "experiments/cli/command_line.h"

namespace viomc::experiments {
namespace {

nlohmann::json ToJson(const evaluation::TrajectoryEvaluation& r,
                      const evaluation::EvaluationOptions& options) {
  nlohmann::json j;
  j["matched"] = r.matched;
  j["alignment"] = evaluation::AlignmentName(options.alignment.mode);
  j["ate_rmse"] = r.ate.translation.rmse;
  j["ate_mean"] = r.ate.translation.mean;
  j["ate_median"] = r.ate.translation.median;
  j["ate_std"] = r.ate.translation.std;
  j["ate_min"] = r.ate.translation.min;
  j["ate_max"] = r.ate.translation.max;
  j["ate_rot_rmse_deg"] = r.ate.rotation_deg.rmse;
  j["ate_rot_mean_deg"] = r.ate.rotation_deg.mean;
  j["ate_rot_max_deg"] = r.ate.rotation_deg.max;
  j["pairs"] = r.rpe.pairs.size();
  j["rpe_delta"] = options.rpe.delta;
  j["rpe_delta_unit"] = evaluation::DeltaUnitName(options.rpe.unit);
  j["rpe_pairs"] = evaluation::PairSelectionName(options.rpe.pairs);
  j["rpe_trans_rmse"] = r.rpe.translation.rmse;
  j["rpe_trans_mean"] = r.rpe.translation.mean;
  j["rpe_trans_median"] = r.rpe.translation.median;
  j["rpe_trans_max"] = r.rpe.translation.max;
  j["rpe_rot_rmse_deg"] = r.rpe.rotation_deg.rmse;
  j["rpe_rot_mean_deg"] = r.rpe.rotation_deg.mean;
  j["rpe_rot_median_deg"] = r.rpe.rotation_deg.median;
  j["rpe_rot_max_deg"] = r.rpe.rotation_deg.max;
  j["scale_factor"] = r.scale_factor;
  j["sim3_scale"] = r.sim3_scale;
  return j;
}

}  // namespace

int RunEval(const std::vector<std::string>& args) {
  std::string groundtruth, estimate, align = "se3", delta_unit = "s", pairs = "all",
                                     format = "auto";
  evaluation::EvaluationOptions options;
  bool json = false;
  po::options_description desc("viomc eval");
  auto add = desc.add_options();
  add("groundtruth", po::value(&groundtruth), "reference pose file (TUM or EuRoC CSV)");
  add("estimate", po::value(&estimate), "estimated pose file (TUM or EuRoC CSV)");
  add("format", po::value(&format)->default_value(format),
      "pose file format of both files: auto (EuRoC when the first data line has a comma), tum "
      "or euroc");
  add("align", po::value(&align)->default_value(align), "alignment: none, se3, sim3 or posyaw");
  add("n-align", po::value(&options.alignment.n_align)->default_value(-1),
      "align on the first N matched poses only (-1 = all)");
  add("delta", po::value(&options.rpe.delta)->default_value(1.0), "RPE pair distance");
  add("rpe-delta", po::value<double>(), "the same as --delta");
  add("delta-unit", po::value(&delta_unit)->default_value(delta_unit),
      "unit of --delta: f (frames), s (seconds) or m (metres of path)");
  add("delta-tolerance", po::value(&options.rpe.relative_tolerance)->default_value(0.1),
      "accepted relative deviation from --delta for s and m, [0, 1)");
  add("pairs", po::value(&pairs)->default_value(pairs),
      "RPE pairs: all (one per start pose, evo --all_pairs) or spaced (evo's default)");
  add("pairs-from-reference", po::bool_switch(&options.rpe.pairs_from_reference),
      "measure the path for -u m on the ground truth instead of the estimate");
  add("max-diff", po::value(&options.association.max_diff_s)->default_value(0.01),
      "largest time difference of matched stamps, s");
  add("json", po::bool_switch(&json), "print one JSON object instead of the summary");
  po::variables_map vm;
  if (!ParseCommandLine(args,
                        "usage: viomc eval --groundtruth A.tum --estimate B.tum [--align se3] "
                        "[--delta 1 --delta-unit s] [--json]",
                        desc, &vm)) {
    return 0;
  }
  Require(!groundtruth.empty(), "groundtruth", "is required");
  Require(!estimate.empty(), "estimate", "is required");
  Require(evaluation::ParseAlignmentMode(align, &options.alignment.mode), "align",
          "unknown alignment '" + align + "' (valid: none, se3, sim3, posyaw)");
  Require(evaluation::ParseDeltaUnit(delta_unit, &options.rpe.unit), "delta-unit",
          "unknown unit '" + delta_unit + "' (valid: f, s, m)");
  Require(evaluation::ParsePairSelection(pairs, &options.rpe.pairs), "pairs",
          "unknown pair selection '" + pairs + "' (valid: all, spaced)");
  core::PoseFileFormat file_format = core::PoseFileFormat::kAuto;
  Require(core::ParsePoseFileFormat(format, &file_format), "format",
          "unknown format '" + format + "' (valid: auto, tum, euroc)");
  if (vm.count("rpe-delta")) {
    Require(vm["delta"].defaulted(), "rpe-delta", "give --delta or --rpe-delta, not both");
    options.rpe.delta = vm["rpe-delta"].as<double>();
  }
  std::string why;
  Require(options.association.IsValid(&why), "max-diff", why);
  Require(options.alignment.IsValid(&why), "n-align", why);
  Require(options.rpe.IsValid(&why), "delta", why);

  const std::vector<core::StampedPose> reference = core::ReadPoses(groundtruth, file_format);
  const std::vector<core::StampedPose> estimated = core::ReadPoses(estimate, file_format);
  evaluation::TrajectoryEvaluation result;
  try {
    result = evaluation::EvaluateTrajectory(reference, estimated, options);
  } catch (const core::InvalidInput& e) {
    throw core::InvalidInput(estimate + " against " + groundtruth + ": " + e.what());
  }
  Require(!result.rpe.pairs.empty(), "delta",
          "no RPE pair is " + std::to_string(options.rpe.delta) + " " + delta_unit +
              " apart among the " + std::to_string(result.matched) + " matched poses");
  if (json) {
    std::cout << ToJson(result, options).dump(2) << "\n";
  } else {
    std::cout << "alignment: " << evaluation::AlignmentName(options.alignment.mode) << "\n"
              << result.BriefReport();
  }
  return 0;
}

}  // namespace viomc::experiments
