#include "simulation/scenario_io.h"

#include <Eigen/Geometry>
#include <sstream>

#include "core/errors.h"
#include "core/text_io.h"
#include "core/time.h"
#include "core/tum_io.h"

namespace viomc::simulation {
namespace {

using core::AppendNumber;

void AppendRow(std::string* out, long long t_ns, std::initializer_list<double> values) {
  AppendNumber(out, t_ns);
  for (double v : values) {
    *out += ',';
    AppendNumber(out, v);
  }
  *out += '\n';
}

Eigen::Quaterniond Quaternion(const core::Mat3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

std::string GroundTruthCsv(const std::vector<core::NavState>& truth) {
  std::string out = std::string(kGroundTruthHeader) + "\n";
  out.reserve(truth.size() * 320);
  for (const core::NavState& x : truth) {
    const Eigen::Quaterniond q = Quaternion(x.R_sb);
    AppendRow(
        &out, x.t_ns,
        {x.T_sb.x(), x.T_sb.y(), x.T_sb.z(), q.x(), q.y(), q.z(), q.w(), x.V_sb.x(), x.V_sb.y(),
         x.V_sb.z(), x.b_g.x(), x.b_g.y(), x.b_g.z(), x.b_a.x(), x.b_a.y(), x.b_a.z()});
  }
  return out;
}

std::string ExactGroundTruthCsv(const std::vector<core::NavState>& truth) {
  std::string out = std::string(kExactGroundTruthHeader) + "\n";
  out.reserve(truth.size() * 460);
  for (const core::NavState& x : truth) {
    const core::Mat3& R = x.R_sb;
    AppendRow(&out, x.t_ns,
              {x.T_sb.x(), x.T_sb.y(), x.T_sb.z(), R(0, 0),   R(0, 1),   R(0, 2),    R(1, 0),
               R(1, 1),    R(1, 2),    R(2, 0),    R(2, 1),   R(2, 2),   x.V_sb.x(), x.V_sb.y(),
               x.V_sb.z(), x.b_g.x(),  x.b_g.y(),  x.b_g.z(), x.b_a.x(), x.b_a.y(),  x.b_a.z()});
  }
  return out;
}

std::string ImuCsv(const std::vector<core::ImuSample>& samples) {
  std::string out = "timestamp_ns,w_x,w_y,w_z,a_x,a_y,a_z\n";
  out.reserve(samples.size() * 130);
  for (const core::ImuSample& s : samples) {
    AppendRow(&out, s.t_ns,
              {s.gyro.x(), s.gyro.y(), s.gyro.z(), s.accel.x(), s.accel.y(), s.accel.z()});
  }
  return out;
}

std::string TracksCsv(const std::vector<core::FeatureFrame>& frames) {
  std::string out = "timestamp_ns,track_id,u,v\n";
  for (const core::FeatureFrame& f : frames) {
    for (const core::FeatureObservation& o : f.features) {
      AppendNumber(&out, static_cast<long long>(f.t_ns));
      out += ',';
      AppendNumber(&out, static_cast<long long>(o.track_id));
      out += ',';
      AppendNumber(&out, o.uv.x());
      out += ',';
      AppendNumber(&out, o.uv.y());
      out += '\n';
    }
  }
  return out;
}

std::string PointsCsv(const std::vector<Vec3>& points) {
  std::string out = "point_id,x,y,z\n";
  for (size_t i = 0; i < points.size(); ++i) {
    AppendRow(&out, static_cast<long long>(i), {points[i].x(), points[i].y(), points[i].z()});
  }
  return out;
}

std::string Number(double v) {
  std::string s;
  AppendNumber(&s, v);
  return s;
}

/// Kalibr camchain: T_cam_imu maps body (IMU) coordinates to camera coordinates, g_cb = g_bc^-1.
std::string CameraYaml(const WorldOptions& o) {
  const core::Pose g_cb = o.g_bc.Inverse();
  std::ostringstream y;
  y << "cam0:\n  T_cam_imu:\n";
  for (int r = 0; r < 4; ++r) {
    y << "  - [";
    for (int c = 0; c < 4; ++c) {
      const double v = r < 3 ? (c < 3 ? g_cb.R(r, c) : g_cb.T(r)) : (c < 3 ? 0.0 : 1.0);
      y << (c ? ", " : "") << Number(v);
    }
    y << "]\n";
  }
  y << "  camera_model: pinhole\n"
    << "  distortion_coeffs: [0.0, 0.0, 0.0, 0.0]\n"
    << "  distortion_model: radtan\n"
    << "  intrinsics: [" << Number(o.camera.fx) << ", " << Number(o.camera.fy) << ", "
    << Number(o.camera.cx) << ", " << Number(o.camera.cy) << "]\n"
    << "  resolution: [" << o.camera.width << ", " << o.camera.height << "]\n"
    << "  rostopic: /cam0/image_raw\n"
    << "  timeshift_cam_imu: 0.0\n";
  return y.str();
}

std::string ImuYaml(const ImuNoiseOptions& o) {
  std::ostringstream y;
  y << "# Continuous-time densities, Kalibr's units.\n"
    << "accelerometer_noise_density: " << Number(o.accelerometer_noise_density)
    << "  # m/s^2/sqrt(Hz)\n"
    << "accelerometer_random_walk: " << Number(o.accelerometer_random_walk)
    << "  # m/s^3/sqrt(Hz)\n"
    << "gyroscope_noise_density: " << Number(o.gyroscope_noise_density) << "  # rad/s/sqrt(Hz)\n"
    << "gyroscope_random_walk: " << Number(o.gyroscope_random_walk) << "  # rad/s^2/sqrt(Hz)\n"
    << "rostopic: /imu0\n"
    << "update_rate: " << Number(static_cast<double>(core::kNsPerSecond) / core::kImuPeriodNs)
    << "  # Hz\n";
  return y.str();
}

}  // namespace

void WriteScenario(const std::string& dir, const World& world, const TrialData& trial,
                   const TrialOptions& options) {
  const std::vector<core::NavState> truth = GroundTruth(world, trial.imu);
  std::vector<core::StampedPose> poses;
  poses.reserve(truth.size());
  for (const auto& x : truth) poses.push_back({core::ToSeconds(x.t_ns), {x.R_sb, x.T_sb}});
  core::WriteFileAtomic(dir + "/groundtruth.tum", core::FormatTum(poses));
  core::WriteFileAtomic(dir + "/groundtruth.csv", GroundTruthCsv(truth));
  core::WriteFileAtomic(dir + "/groundtruth_exact.csv", ExactGroundTruthCsv(truth));
  core::WriteFileAtomic(dir + "/imu.csv", ImuCsv(trial.imu.samples));
  core::WriteFileAtomic(dir + "/tracks.csv", TracksCsv(trial.frames));
  core::WriteFileAtomic(dir + "/points.csv", PointsCsv(world.points));
  core::WriteFileAtomic(dir + "/camera.yaml", CameraYaml(world.options));
  core::WriteFileAtomic(dir + "/imu.yaml", ImuYaml(options.imu));
}

std::vector<core::NavState> ReadGroundTruthCsv(const std::string& path) {
  const std::string text = core::ReadFile(path);
  std::vector<core::NavState> truth;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = path + ":" + std::to_string(number);
    if (number == 1) {
      if (line.rfind("timestamp_ns", 0) != 0) {
        throw core::InvalidInput(where + ": expected the header '" +
                                 std::string(kGroundTruthHeader) + "'");
      }
      continue;
    }
    if (line.empty()) continue;
    const auto f = core::SplitFields(line, ',');
    if (f.size() != 17) {
      throw core::InvalidInput(where + ": expected 17 columns, found " + std::to_string(f.size()));
    }
    double v[17];
    for (int i = 1; i < 17; ++i) v[i] = core::ParseFinite(f[i], where, "value");
    core::NavState x;
    x.t_ns = core::ParseInteger(f[0], where, "timestamp_ns");
    if (!truth.empty() && x.t_ns <= truth.back().t_ns) {
      throw core::InvalidInput(where + ": timestamps must increase");
    }
    x.T_sb = Vec3(v[1], v[2], v[3]);
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-6) {
      throw core::InvalidInput(where + ": quaternion is not of unit norm");
    }
    x.R_sb = q.normalized().toRotationMatrix();
    x.V_sb = Vec3(v[8], v[9], v[10]);
    x.b_g = Vec3(v[11], v[12], v[13]);
    x.b_a = Vec3(v[14], v[15], v[16]);
    truth.push_back(x);
  }
  if (truth.size() < 2) throw core::InvalidInput(path + ": fewer than two ground-truth rows");
  return truth;
}

}  // namespace viomc::simulation
