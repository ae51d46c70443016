#include "simulation/scenario_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "core/text_io.h"

namespace viomc::simulation {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const char* name) {
  const fs::path dir = fs::temp_directory_path() / (std::string("viomc_test_") + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

TEST(ScenarioIo, GroundTruthRoundTripsExactly) {
  WorldOptions wo;
  wo.trajectory.duration_s = 1.0;
  const World w = MakeWorld(wo);
  const TrialData t = MakeTrial(w, TrialOptions{}, TrialKey{});
  const std::string dir = TempDir("roundtrip");
  WriteScenario(dir, w, t, TrialOptions{});
  const auto read = ReadGroundTruthCsv(dir + "/groundtruth.csv");
  const auto truth = GroundTruth(w, t.imu);
  ASSERT_EQ(read.size(), truth.size());
  for (size_t k = 0; k < truth.size(); ++k) {
    EXPECT_EQ(read[k].t_ns, truth[k].t_ns);
    EXPECT_EQ(read[k].T_sb, truth[k].T_sb);  // shortest round-trip text is exact
    EXPECT_EQ(read[k].b_a, truth[k].b_a);
    // Matrix -> quaternion -> matrix costs a few eps per entry.
    EXPECT_LT((read[k].R_sb - truth[k].R_sb).norm(), 1e-14);
  }
  for (const char* file :
       {"groundtruth.tum", "imu.csv", "tracks.csv", "points.csv", "camera.yaml", "imu.yaml"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + file)) << file;
  }
  const std::string imu = core::ReadFile(dir + "/imu.csv");
  EXPECT_EQ(imu.substr(0, imu.find('\n')), "timestamp_ns,w_x,w_y,w_z,a_x,a_y,a_z");
  const std::string cam = core::ReadFile(dir + "/camera.yaml");
  EXPECT_NE(cam.find("T_cam_imu"), std::string::npos);
  EXPECT_NE(cam.find("intrinsics: [275, 275, 320, 240]"), std::string::npos);
}

TEST(ScenarioIo, MalformedGroundTruthNamesFileAndLine) {
  const std::string dir = TempDir("malformed");
  const std::string path = dir + "/groundtruth.csv";
  auto expect_error = [&](const std::string& body, const std::string& where) {
    std::ofstream(path) << kGroundTruthHeader << "\n" << body;
    try {
      ReadGroundTruthCsv(path);
      ADD_FAILURE() << "no error for: " << body;
    } catch (const core::InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(path + ":" + where), std::string::npos) << e.what();
    }
  };
  const std::string good = "0,0,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0\n";
  expect_error(good + "2500000,0,0,0,0,0,0,1,0,0,0,0,0,0,0,0\n", "3");      // 16 columns
  expect_error(good + "2500000,x,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0\n", "3");    // not a number
  expect_error(good + "2500000,nan,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0\n", "3");  // NaN
  expect_error(good + good, "3");                                           // not increasing
}

}  // namespace
}  // namespace viomc::simulation
