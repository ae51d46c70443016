#include "core/tum_io.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core/errors.h"
#include "core/text_io.h"

namespace viomc::core {
namespace {

/// The message of the InvalidInput that parse (ParseTum by default) throws on `text` under the
/// name `name` ("" if none).
std::string ParseError(const std::string& text, const std::string& name = "f.tum",
                       std::vector<StampedPose> (*parse)(const std::string&,
                                                         const std::string&) = ParseTum) {
  try {
    parse(text, name);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(TumIoTest, RoundTripsFormatTum) {
  std::vector<StampedPose> poses(3);
  for (int k = 0; k < 3; ++k) {
    poses[k].t_s = 0.04 * k;
    poses[k].g.R = Exp(Vec3(0.1 * k, -0.2, 0.3 * k));
    poses[k].g.T = Vec3(k, 1.0 / 3.0, -2.5);
  }
  const std::vector<StampedPose> back = ParseTum(FormatTum(poses), "x");
  ASSERT_EQ(back.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(back[k].t_s, poses[k].t_s);
    EXPECT_EQ(back[k].g.T, poses[k].g.T);  // shortest round-trip text is exact
    EXPECT_LT((back[k].g.R - poses[k].g.R).norm(), 1e-14);
  }
}

TEST(TumIoTest, CommentsWhitespaceAndUnnormalizedQuaternions) {
  const std::string text =
      "# timestamp tx ty tz qx qy qz qw\n"
      "\n"
      "  0.0\t1 2 3  0 0 0 2\r\n"
      "   # an indented comment\n"
      "0.1 1 2 3 0 0 1 1\n";
  const std::vector<StampedPose> poses = ParseTum(text, "x");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].g.R, Mat3::Identity());  // (0, 0, 0, 2) normalized
  EXPECT_NEAR(RotationAngle(poses[1].g.R), M_PI / 2.0, 1e-15);
  EXPECT_EQ(poses[1].g.T, Vec3(1, 2, 3));
  EXPECT_EQ(ParseTum("\xEF\xBB\xBF"
                     "0 1 2 3 0 0 0 1\n",
                     "bom")
                .size(),
            1u);
}

TEST(TumIoTest, ErrorsNameFileAndLine) {
  EXPECT_EQ(
      ParseError("0 1 2 3 0 0 0 1\n# c\n0.1 1 2 3 0 0 1\n").rfind("f.tum:3: expected 8 columns", 0),
      0u);
  EXPECT_EQ(ParseError("0 1 2 3 0 0 0 1 9\n").rfind("f.tum:1: expected 8 columns", 0), 0u);
  EXPECT_EQ(ParseError("0 1 two 3 0 0 0 1\n").rfind("f.tum:1: ty 'two'", 0), 0u);
  EXPECT_EQ(ParseError("0 1 2 3 0 0 0 1\nnan 1 2 3 0 0 0 1\n").rfind("f.tum:2: t 'nan'", 0), 0u);
  EXPECT_EQ(ParseError("0 1 2 inf 0 0 0 1\n").rfind("f.tum:1: tz 'inf'", 0), 0u);
  EXPECT_EQ(ParseError("0 1 2 3 0 0 0 0\n").rfind("f.tum:1: the quaternion has zero norm", 0), 0u);
  EXPECT_EQ(ParseError("0 1 2 3 0 0 1e308 1e308\n"), "f.tum:1: the quaternion's norm overflows");
  EXPECT_EQ(ParseError("0 1e10 2 3 0 0 0 1\n"), "f.tum:1: tx '1e10' is beyond 1e9 m");
  EXPECT_EQ(ParseError("0 1 2 1e9 0 0 0 1\n"), "");  // the bound itself is a coordinate
  EXPECT_EQ(ParseError("1 1 2 3 0 0 0 1\n0.5 1 2 3 0 0 0 1\n")
                .rfind("f.tum:2: time stamp goes backwards", 0),
            0u);
  EXPECT_EQ(ParseError("1 1 2 3 0 0 0 1\n1 1 2 3 0 0 0 1\n"), "");  // equal stamps are accepted
  EXPECT_EQ(ParseError(""), "");
}

TEST(TumIoTest, MissingFileIsInvalidInput) {
  try {
    ReadTum("/nonexistent/dir/traj.tum");
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/dir/traj.tum: cannot read");
  }
}

TEST(TumIoTest, ReadsAFile) {
  const std::string path = ::testing::TempDir() + "/tum_io_test.tum";
  WriteFileAtomic(path, "0 1 2 3 0 0 0 1\n0.04 4 5 6 0 0 0 1\n");
  EXPECT_EQ(ReadTum(path).size(), 2u);
  std::remove(path.c_str());
}

/// The message of the InvalidInput that ParseEurocGroundTruth throws on `text` ("" if none).
std::string EurocError(const std::string& text) {
  return ParseError(text, "gt.csv", ParseEurocGroundTruth);
}

TEST(EurocGroundTruthTest, ReadsNanosecondsPositionAndWxyzQuaternion) {
  // The first two lines of EuRoC MH_01's state_groundtruth_estimate0/data.csv layout: a '#'
  // header and 17 columns (velocity and biases are ignored).
  const std::string text =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x, "
      "b_w_RS_S_y, b_w_RS_S_z, b_a_RS_S_x, b_a_RS_S_y, b_a_RS_S_z\r\n"
      "1403636580838555648,4.688319,-1.786938,0.783338,0,0,0,2,0.1,0.2,0.3,0,0,0,0,0,0\r\n"
      "1403636580843555328,4.5,-1.5,0.5,1,0,0,1,0,0,0,0,0,0,0,0,0\r\n";
  const std::vector<StampedPose> poses = ParseEurocGroundTruth(text, "gt.csv");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].t_s, 1403636580838555648.0 / 1e9);  // evo: stamps / 1e9
  EXPECT_EQ(poses[0].g.T, Vec3(4.688319, -1.786938, 0.783338));
  // q = (w, x, y, z) = (0, 0, 0, 2) normalized: a half turn about z (w first, unlike TUM).
  EXPECT_LT((poses[0].g.R - Exp(Vec3(0, 0, M_PI))).norm(), 1e-15);
  // (1, 0, 0, 1) / sqrt(2): a quarter turn about z.
  EXPECT_LT((poses[1].g.R - Exp(Vec3(0, 0, M_PI / 2))).norm(), 1e-15);
  EXPECT_EQ(poses[1].g.T, Vec3(4.5, -1.5, 0.5));
  // A header line without '#' is skipped too; a header anywhere else is an error.
  EXPECT_EQ(ParseEurocGroundTruth("timestamp,x,y,z,qw,qx,qy,qz\n5,1,2,3,1,0,0,0\n", "a").size(),
            1u);
  EXPECT_EQ(EurocError("5,1,2,3,1,0,0,0\ntimestamp,x,y,z,qw,qx,qy,qz\n")
                .rfind("gt.csv:2: timestamp_ns 'timestamp' is not an integer", 0),
            0u);
}

TEST(EurocGroundTruthTest, ErrorsNameFileAndLine) {
  EXPECT_EQ(EurocError("# h\n5,1,2,3,1,0,0\n").rfind("gt.csv:2: expected at least 8", 0), 0u);
  EXPECT_EQ(EurocError("5.5,1,2,3,1,0,0,0\n").rfind("gt.csv:1: timestamp_ns '5.5'", 0), 0u);
  EXPECT_EQ(EurocError("5,1,y,3,1,0,0,0\n").rfind("gt.csv:1: py 'y' is not a finite number", 0),
            0u);
  EXPECT_EQ(EurocError("5,1,2,3,0,0,0,0\n").rfind("gt.csv:1: the quaternion has zero norm", 0), 0u);
  EXPECT_EQ(EurocError("9,1,2,3,1,0,0,0\n8,1,2,3,1,0,0,0\n")
                .rfind("gt.csv:2: time stamp goes backwards", 0),
            0u);
  // The pose checks ParseTum has (one function of both readers): a coordinate beyond 1e9 m
  // would overflow the metrics' sums of squares, a quaternion of 1e308 components has no finite
  // norm (before, both were read: the second as the zero matrix).
  EXPECT_EQ(EurocError("5,1,2,3,1,0,0,0\n6,1,-1e10,3,1,0,0,0\n"),
            "gt.csv:2: py '-1e10' is beyond 1e9 m");
  EXPECT_EQ(EurocError("5,1,2,3,1e308,1e308,0,0\n"), "gt.csv:1: the quaternion's norm overflows");
  EXPECT_EQ(EurocError("5,1,2,3,1,nan,0,0\n"), "gt.csv:1: qx 'nan' is not a finite number");
  EXPECT_EQ(EurocError("5,1,2,3,1,0,0,inf\n"), "gt.csv:1: qz 'inf' is not a finite number");
  // viomc's own groundtruth.csv has the quaternion x y z w: refused, not misread.
  EXPECT_EQ(EurocError("timestamp_ns,p_x,p_y,p_z,q_x,q_y,q_z,q_w,v_x\n0,0,0,0,0,0,0,1,0\n")
                .rfind("gt.csv:1: this is viomc's groundtruth.csv", 0),
            0u);
}

TEST(EurocGroundTruthTest, FormatDetectionAndNames) {
  EXPECT_EQ(DetectPoseFileFormat("# a, comment\n0 1 2 3 0 0 0 1\n"), PoseFileFormat::kTum);
  EXPECT_EQ(DetectPoseFileFormat("#timestamp, p\n5,1,2,3,1,0,0,0\n"), PoseFileFormat::kEuroc);
  EXPECT_EQ(DetectPoseFileFormat(""), PoseFileFormat::kTum);
  PoseFileFormat format = PoseFileFormat::kTum;
  EXPECT_TRUE(ParsePoseFileFormat("euroc", &format));
  EXPECT_EQ(format, PoseFileFormat::kEuroc);
  EXPECT_FALSE(ParsePoseFileFormat("csv", &format));
  EXPECT_EQ(format, PoseFileFormat::kEuroc);
  // The same poses written both ways read back alike through ReadPoses(kAuto).
  const std::string tum = ::testing::TempDir() + "/tum_io_test_auto.tum";
  const std::string csv = ::testing::TempDir() + "/tum_io_test_auto.csv";
  WriteFileAtomic(tum, "0.5 1 2 3 0 0.6 0 0.8\n");
  WriteFileAtomic(csv, "500000000,1,2,3,0.8,0,0.6,0\n");
  const std::vector<StampedPose> a = ReadPoses(tum, PoseFileFormat::kAuto);
  const std::vector<StampedPose> b = ReadPoses(csv, PoseFileFormat::kAuto);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].t_s, b[0].t_s);
  EXPECT_EQ(a[0].g.T, b[0].g.T);
  EXPECT_LT((a[0].g.R - b[0].g.R).norm(), 1e-15);
  EXPECT_THROW(ReadPoses(tum, PoseFileFormat::kEuroc), InvalidInput);  // 1 field per line
  std::remove(tum.c_str());
  std::remove(csv.c_str());
}

}  // namespace
}  // namespace viomc::core
