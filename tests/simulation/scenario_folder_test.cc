/// The scenario folder read back: `viomc simulate --noise-free`'s files give the world that wrote
/// them bit for bit (so a trial on either is the same trial), and every bad file is refused naming
/// file:line.
#include "simulation/scenario_folder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "core/errors.h"
#include "core/text_io.h"
#include "simulation/scenario_io.h"

namespace viomc::simulation {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("viomc_test_folder_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

/// A 1.2 s world (frames 0..30, tick 480 the last: a frame falls on it) and its noise-free
/// folder, as `viomc simulate --noise-free` writes them (imu.yaml: the default densities).
struct Written {
  World world;
  std::string dir;
};

Written WriteNoiseFree(const std::string& name) {
  WorldOptions options;
  options.trajectory.duration_s = 1.2;
  options.world_seed = 5;
  Written w{MakeWorld(options), TempDir(name)};
  TrialOptions noise_free;
  noise_free.imu = {0.0, 0.0, 0.0, 0.0};
  WriteScenario(w.dir, w.world, MakeTrial(w.world, noise_free, TrialKey{}), TrialOptions{});
  return w;
}

TEST(ScenarioFolder, NoiseFreeFolderReadsBackAsTheWorldBitForBit) {
  const Written w = WriteNoiseFree("exact");
  const ScenarioFolder read = ReadScenarioFolder(w.dir);
  EXPECT_TRUE(read.has_truth);
  EXPECT_EQ(read.truth_file, "groundtruth_exact.csv");
  EXPECT_EQ(read.checksum.size(), 16u);
  ASSERT_EQ(read.world.trajectory.size(), w.world.trajectory.size());
  for (size_t k = 0; k < w.world.trajectory.size(); ++k) {
    const TrajectorySample &a = w.world.trajectory[k], &b = read.world.trajectory[k];
    ASSERT_EQ(a.t_ns, b.t_ns);
    ASSERT_EQ(a.R_sb, b.R_sb) << k;
    ASSERT_EQ(a.T_sb, b.T_sb) << k;
    ASSERT_EQ(a.V_sb, b.V_sb) << k;
    if (k + 1 < w.world.trajectory.size()) {  // tick N's inputs are never used
      ASSERT_EQ(a.gyro_b, b.gyro_b) << k;
      ASSERT_EQ(a.accel_b, b.accel_b) << k;
    }
  }
  ASSERT_EQ(read.world.frames.size(), w.world.frames.size());
  ASSERT_EQ(read.world.frames.back().tick, 480);
  for (size_t i = 0; i < w.world.frames.size(); ++i) {
    const PerfectFrame &a = w.world.frames[i], &b = read.world.frames[i];
    ASSERT_EQ(a.t_ns, b.t_ns);
    ASSERT_EQ(a.tick, b.tick);
    ASSERT_EQ(a.observations.size(), b.observations.size()) << i;
    for (size_t j = 0; j < a.observations.size(); ++j) {
      ASSERT_EQ(a.observations[j].track_id, b.observations[j].track_id);
      ASSERT_EQ(a.observations[j].uv, b.observations[j].uv);
    }
  }
  EXPECT_EQ(read.world.options.g_bc.R, w.world.options.g_bc.R);
  EXPECT_EQ(read.world.options.g_bc.T, w.world.options.g_bc.T);
  EXPECT_FALSE(std::signbit(read.world.options.g_bc.T.x()));  // +0 as the world's, not -0
  EXPECT_EQ(read.world.options.camera.fx, w.world.options.camera.fx);
  EXPECT_EQ(read.world.options.camera.width, w.world.options.camera.width);
  EXPECT_EQ(read.world.options.trajectory.duration_s, w.world.options.trajectory.duration_s);
  const ImuNoiseOptions defaults;
  EXPECT_EQ(read.imu.accelerometer_random_walk, defaults.accelerometer_random_walk);
  EXPECT_EQ(read.imu.gyroscope_noise_density, defaults.gyroscope_noise_density);

  // A trial with every corruption and the IMU noise is then the same trial on either world.
  TrialOptions noisy;
  noisy.corruption = {1.0, 0.05, 0.1};
  const TrialKey key{7, 2, 3};
  const TrialData a = MakeTrial(w.world, noisy, key), b = MakeTrial(read.world, noisy, key);
  ASSERT_EQ(a.imu.samples.size(), b.imu.samples.size());
  for (size_t k = 0; k < a.imu.samples.size(); ++k) {
    ASSERT_EQ(a.imu.samples[k].gyro, b.imu.samples[k].gyro);
    ASSERT_EQ(a.imu.samples[k].accel, b.imu.samples[k].accel);
  }
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    ASSERT_EQ(a.frames[i].features.size(), b.frames[i].features.size());
    for (size_t j = 0; j < a.frames[i].features.size(); ++j) {
      ASSERT_EQ(a.frames[i].features[j].uv, b.frames[i].features[j].uv);
    }
  }
}

TEST(ScenarioFolder, QuaternionTruthAndStartStateOnly) {
  const Written w = WriteNoiseFree("fallbacks");
  fs::remove(w.dir + "/groundtruth_exact.csv");
  const ScenarioFolder csv = ReadScenarioFolder(w.dir);
  EXPECT_TRUE(csv.has_truth);
  EXPECT_EQ(csv.truth_file, "groundtruth.csv");
  for (size_t k = 0; k < w.world.trajectory.size(); ++k) {
    // Matrix -> quaternion -> matrix: a few eps per entry.
    ASSERT_LT((csv.world.trajectory[k].R_sb - w.world.trajectory[k].R_sb).norm(), 1e-14);
  }
  // Without ground truth: start.csv, one row at t = 0; the truth after tick 0 is unknown (NaN).
  const std::string gt = core::ReadFile(w.dir + "/groundtruth.csv");
  const size_t second_row = gt.find('\n', gt.find('\n') + 1) + 1;
  core::WriteFileAtomic(w.dir + "/start.csv", gt.substr(0, second_row));
  fs::remove(w.dir + "/groundtruth.csv");
  const ScenarioFolder start = ReadScenarioFolder(w.dir);
  EXPECT_FALSE(start.has_truth);
  EXPECT_EQ(start.truth_file, "start.csv");
  EXPECT_EQ(start.world.trajectory[0].T_sb, w.world.trajectory[0].T_sb);
  EXPECT_TRUE(std::isnan(start.world.trajectory[1].T_sb.x()));
  EXPECT_NE(start.checksum, csv.checksum);
}

/// Replaces the first occurrence of `from` in the file by `to`.
void Edit(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = core::ReadFile(path);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << path;
  text.replace(at, from.size(), to);
  core::WriteFileAtomic(path, text);
}

/// The n-th line (1-based) of a file.
std::string Line(const std::string& path, int n) {
  const std::string text = core::ReadFile(path);
  size_t start = 0;
  for (int i = 1; i < n; ++i) start = text.find('\n', start) + 1;
  return text.substr(start, text.find('\n', start) - start);
}

TEST(ScenarioFolder, EveryBadFileIsRefusedNamingFileAndLine) {
  struct Case {
    const char* what;
    std::function<void(const std::string& dir)> edit;
    std::string expected;  // in the message, after the folder's path
  };
  const std::vector<Case> cases = {
      {"missing tracks", [](const std::string& d) { fs::remove(d + "/tracks.csv"); },
       ": no tracks.csv"},
      {"IMU off its 400 Hz tick",
       [](const std::string& d) { Edit(d + "/imu.csv", "\n7500000,", "\n7500001,"); },
       "/imu.csv:5: timestamp 7500001 ns"},
      {"IMU column missing",
       [](const std::string& d) {
         const std::string row = Line(d + "/imu.csv", 3);
         Edit(d + "/imu.csv", row, row.substr(0, row.rfind(',')));
       },
       "/imu.csv:3: expected 7 columns"},
      {"IMU value not a number",
       [](const std::string& d) { Edit(d + "/imu.csv", "\n2500000,", "\n2500000,x"); },
       "/imu.csv:3: w_x 'x"},
      {"IMU rate",
       [](const std::string& d) { Edit(d + "/imu.yaml", "update_rate: 400", "update_rate: 200"); },
       "/imu.yaml:7: update_rate 200"},
      {"IMU density missing",
       [](const std::string& d) { Edit(d + "/imu.yaml", "gyroscope_random_walk", "gyro_rw"); },
       "/imu.yaml: no gyroscope_random_walk"},
      {"track between frames",
       [](const std::string& d) { Edit(d + "/tracks.csv", "\n40000000,", "\n40000001,"); },
       "is not a camera frame"},
      {"track after the IMU's end",
       [](const std::string& d) {
         std::ofstream(d + "/tracks.csv", std::ios::app) << "1240000000,99999,1,1\n";
       },
       "is after the IMU's last tick"},
      {"track ids out of order",
       [](const std::string& d) {
         const std::string row = Line(d + "/tracks.csv", 2);
         Edit(d + "/tracks.csv", row + "\n", row + "\n" + row + "\n");
       },
       "/tracks.csv:3: track_id"},
      {"distortion",
       [](const std::string& d) {
         Edit(d + "/camera.yaml", "[0.0, 0.0, 0.0, 0.0]", "[0.1, 0.0, 0.0, 0.0]");
       },
       "/camera.yaml:8: distortion is not supported"},
      {"camera model", [](const std::string& d) { Edit(d + "/camera.yaml", "pinhole", "omni"); },
       "/camera.yaml:7: camera_model 'omni'"},
      {"second camera",
       [](const std::string& d) { std::ofstream(d + "/camera.yaml", std::ios::app) << "cam1:\n"; },
       "only one camera"},
      {"truth row missing",
       [](const std::string& d) {
         const std::string row = Line(d + "/groundtruth_exact.csv", 482);
         Edit(d + "/groundtruth_exact.csv", row + "\n", "");
       },
       "/groundtruth_exact.csv: 480 rows, expected 481"},
      {"truth carries a bias",
       [](const std::string& d) {
         fs::remove(d + "/groundtruth_exact.csv");
         const std::string row = Line(d + "/groundtruth.csv", 4);
         Edit(d + "/groundtruth.csv", row, row.substr(0, row.size() - 1) + "1e-3");
       },
       "/groundtruth.csv:4: the true bias is not zero"},
      {"no truth and no start",
       [](const std::string& d) {
         fs::remove(d + "/groundtruth_exact.csv");
         fs::remove(d + "/groundtruth.csv");
       },
       ": no start.csv"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const Written w = WriteNoiseFree("bad");
    c.edit(w.dir);
    try {
      ReadScenarioFolder(w.dir);
      ADD_FAILURE() << "accepted";
    } catch (const core::InvalidInput& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(w.dir, 0), 0u) << message;
      EXPECT_NE(message.find(c.expected), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace viomc::simulation
