#include "simulation/scenario_folder.h"

#include <Eigen/Geometry>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>

#include "core/errors.h"
#include "core/random.h"
#include "core/text_io.h"
#include "core/time.h"
#include "simulation/scenario_io.h"

namespace viomc::simulation {
namespace {

using core::InvalidInput;
using Fields = std::vector<std::string_view>;

/// The files read so far and their text, for the checksum.
struct Reader {
  std::string dir;
  std::string hashed;  // name '\0' content '\0' of every file read, in reading order
  std::vector<std::string> files;

  std::string Path(const std::string& name) const { return dir + "/" + name; }
  bool Exists(const std::string& name) const {
    std::error_code ec;
    return std::filesystem::is_regular_file(Path(name), ec);
  }
  /// The text of a file that must be there.
  std::string Read(const std::string& name, const char* what) {
    if (!Exists(name)) {
      throw InvalidInput(dir + ": no " + name + " (" + what +
                         "; a scenario folder holds imu.csv, tracks.csv, camera.yaml, imu.yaml "
                         "and groundtruth_exact.csv, groundtruth.csv or start.csv)");
    }
    std::string text = core::ReadFile(Path(name));
    hashed += name + '\0' + text + '\0';
    files.push_back(name);
    return text;
  }
};

/// Calls visit(fields, where) for each data line of a CSV file: '#' lines and empty lines are
/// skipped, and so is the first line when its first field is not a number (a header). Checks the
/// column count.
void ForEachCsvRow(const std::string& text, const std::string& path, size_t columns,
                   const char* header,
                   const std::function<void(const Fields&, const std::string&)>& visit) {
  core::ForEachLine(text, [&](std::string_view line, int number) {
    if (line.empty() || line.front() == '#') return true;
    const Fields f = core::SplitFields(line, ',');
    if (number == 1 && !f.empty() && !f[0].empty() &&
        !(std::isdigit(static_cast<unsigned char>(f[0][0])) || f[0][0] == '-')) {
      return true;  // the header
    }
    const std::string where = path + ":" + std::to_string(number);
    if (f.size() != columns) {
      throw InvalidInput(where + ": expected " + std::to_string(columns) + " columns '" + header +
                         "', found " + std::to_string(f.size()));
    }
    visit(f, where);
    return true;
  });
}

std::string Ns(int64_t t_ns) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%lld ns (%.4f s)", static_cast<long long>(t_ns),
                core::ToSeconds(t_ns));
  return buffer;
}

/// imu.csv into trajectory[k].gyro_b / accel_b; sets up ticks 0..N.
void ReadImu(Reader* reader, std::vector<TrajectorySample>* trajectory) {
  const std::string name = "imu.csv";
  const std::string text = reader->Read(name, "the true IMU at 400 Hz");
  const std::string path = reader->Path(name);
  const char* header = "timestamp_ns,w_x,w_y,w_z,a_x,a_y,a_z";
  ForEachCsvRow(text, path, 7, header, [&](const Fields& f, const std::string& where) {
    const int64_t k = static_cast<int64_t>(trajectory->size());
    const int64_t t_ns = core::ParseInteger(f[0], where, "timestamp_ns");
    if (t_ns != k * core::kImuPeriodNs) {
      throw InvalidInput(where + ": timestamp " + Ns(t_ns) + " is not sample " + std::to_string(k) +
                         " at " + Ns(k * core::kImuPeriodNs) +
                         " (viomc's IMU rate is a fixed 400 Hz from t = 0, 2.5 ms steps)");
    }
    static const char* const kColumns[6] = {"w_x", "w_y", "w_z", "a_x", "a_y", "a_z"};
    double v[6];
    for (int i = 0; i < 6; ++i) v[i] = core::ParseFinite(f[i + 1], where, kColumns[i]);
    TrajectorySample s;
    s.t_ns = t_ns;
    s.gyro_b = Vec3(v[0], v[1], v[2]);
    s.accel_b = Vec3(v[3], v[4], v[5]);
    trajectory->push_back(s);
  });
  if (trajectory->empty()) throw InvalidInput(path + ": no IMU samples");
  TrajectorySample last;  // tick N: the state after the last sample, no input of its own
  last.t_ns = static_cast<int64_t>(trajectory->size()) * core::kImuPeriodNs;
  trajectory->push_back(last);
}

/// The frames of tracks.csv at every 16th tick of 0..N (empty where the file has no row).
std::vector<PerfectFrame> ReadTracks(Reader* reader, int64_t last_tick) {
  const std::string name = "tracks.csv";
  const std::string text = reader->Read(name, "the noise-free feature tracks");
  const std::string path = reader->Path(name);
  std::vector<PerfectFrame> frames(static_cast<size_t>(last_tick / core::kImuTicksPerFrame + 1));
  for (size_t i = 0; i < frames.size(); ++i) {
    frames[i].tick = static_cast<int64_t>(i) * core::kImuTicksPerFrame;
    frames[i].t_ns = frames[i].tick * core::kImuPeriodNs;
  }
  int64_t previous_ns = -1;
  ForEachCsvRow(
      text, path, 4, "timestamp_ns,track_id,u,v", [&](const Fields& f, const std::string& where) {
        const int64_t t_ns = core::ParseInteger(f[0], where, "timestamp_ns");
        if (t_ns < 0 || t_ns % core::kFramePeriodNs != 0) {
          throw InvalidInput(where + ": timestamp " + Ns(t_ns) +
                             " is not a camera frame (frames are every 40 ms from t = 0, each 16th "
                             "IMU tick)");
        }
        if (t_ns > last_tick * core::kImuPeriodNs) {
          throw InvalidInput(where + ": frame at " + Ns(t_ns) +
                             " is after the IMU's last tick at " +
                             Ns(last_tick * core::kImuPeriodNs) + " (imu.csv)");
        }
        if (t_ns < previous_ns) {
          throw InvalidInput(where +
                             ": timestamp goes backwards (the previous row has a later one)");
        }
        previous_ns = t_ns;
        PerfectObservation o;
        o.track_id = core::ParseInteger(f[1], where, "track_id");
        if (o.track_id < 0) throw InvalidInput(where + ": track_id must be >= 0");
        o.point_id = -1;
        o.uv = Vec2(core::ParseFinite(f[2], where, "u"), core::ParseFinite(f[3], where, "v"));
        PerfectFrame& frame = frames[static_cast<size_t>(t_ns / core::kFramePeriodNs)];
        if (!frame.observations.empty() && o.track_id <= frame.observations.back().track_id) {
          throw InvalidInput(
              where + ": track_id " + std::to_string(o.track_id) +
              " repeats or decreases within its frame (rows of a frame are sorted by "
              "track id)");
        }
        frame.observations.push_back(o);
      });
  return frames;
}

/// The bracketed list "[a, b, ...]" of a YAML value, as numbers.
std::vector<double> ParseList(std::string_view value, size_t count, const std::string& where,
                              const char* key) {
  while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
  while (!value.empty() && value.back() == ' ') value.remove_suffix(1);
  if (value.size() < 2 || value.front() != '[' || value.back() != ']') {
    throw InvalidInput(where + ": " + key + " must be a list [" +
                       std::string(count == 4 ? "a, b, c, d" : "a, b") + "]");
  }
  const Fields f = core::SplitFields(value.substr(1, value.size() - 2), ',');
  if (f.size() != count) {
    throw InvalidInput(where + ": " + key + " must have " + std::to_string(count) +
                       " entries, found " + std::to_string(f.size()));
  }
  std::vector<double> out;
  for (std::string_view x : f) {
    while (!x.empty() && x.front() == ' ') x.remove_prefix(1);
    while (!x.empty() && x.back() == ' ') x.remove_suffix(1);
    out.push_back(core::ParseFinite(x, where, key));
  }
  return out;
}

/// A "key: value  # comment" line split, indentation and comment removed; false when the line
/// holds no key.
bool SplitYamlLine(std::string_view line, std::string_view* key, std::string_view* value,
                   int* indent) {
  const size_t hash = line.find('#');
  if (hash != std::string_view::npos) line = line.substr(0, hash);
  size_t i = 0;
  while (i < line.size() && line[i] == ' ') ++i;
  *indent = static_cast<int>(i);
  line.remove_prefix(i);
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
  if (line.empty()) return false;
  const size_t colon = line.find(':');
  if (colon == std::string_view::npos || line.front() == '-') {
    *key = {};
    *value = line;
    return true;
  }
  *key = line.substr(0, colon);
  *value = line.substr(colon + 1);
  while (!value->empty() && value->front() == ' ') value->remove_prefix(1);
  return true;
}

/// camera.yaml (Kalibr camchain, cam0 only) into the world's camera and g_bc.
void ReadCamera(Reader* reader, WorldOptions* world) {
  const std::string name = "camera.yaml";
  const std::string text = reader->Read(name, "the Kalibr camchain of the camera");
  const std::string path = reader->Path(name);
  core::Pose g_cb;
  int matrix_rows = -1;  // rows of T_cam_imu read, -1 before its key
  bool has_intrinsics = false, has_resolution = false, in_cam0 = false;
  core::ForEachLine(text, [&](std::string_view line, int number) {
    const std::string where = path + ":" + std::to_string(number);
    std::string_view key, value;
    int indent = 0;
    if (!SplitYamlLine(line, &key, &value, &indent)) return true;
    if (indent == 0) {
      if (key != "cam0") {
        throw InvalidInput(where + ": '" + core::Excerpt(key.empty() ? value : key) +
                           "': only one camera, cam0, is supported");
      }
      in_cam0 = true;
      return true;
    }
    if (!in_cam0) throw InvalidInput(where + ": expected 'cam0:' first");
    if (key.empty()) {  // a "- [..]" row of T_cam_imu
      if (matrix_rows < 0 || matrix_rows >= 4) {
        throw InvalidInput(where + ": a list row outside T_cam_imu's four rows");
      }
      value.remove_prefix(1);
      const std::vector<double> row = ParseList(value, 4, where, "T_cam_imu row");
      if (matrix_rows < 3) {
        for (int c = 0; c < 3; ++c) g_cb.R(matrix_rows, c) = row[c];
        g_cb.T(matrix_rows) = row[3];
      } else if (row[0] != 0.0 || row[1] != 0.0 || row[2] != 0.0 || row[3] != 1.0) {
        throw InvalidInput(where + ": the last row of T_cam_imu must be [0, 0, 0, 1]");
      }
      ++matrix_rows;
      return true;
    }
    if (matrix_rows >= 0 && matrix_rows < 4) {
      throw InvalidInput(where + ": T_cam_imu needs four rows '- [a, b, c, d]'");
    }
    if (key == "T_cam_imu") {
      matrix_rows = 0;
    } else if (key == "camera_model") {
      if (value != "pinhole") {
        throw InvalidInput(where + ": camera_model '" + core::Excerpt(value) +
                           "' is not supported (pinhole only)");
      }
    } else if (key == "distortion_coeffs") {
      const Fields f = core::SplitFields(value.substr(value.find('[') + 1), ',');
      for (std::string_view x : f) {
        while (!x.empty() && (x.front() == ' ' || x.front() == '[')) x.remove_prefix(1);
        while (!x.empty() && (x.back() == ' ' || x.back() == ']')) x.remove_suffix(1);
        if (x.empty()) continue;
        if (core::ParseFinite(x, where, "distortion_coeffs") != 0.0) {
          throw InvalidInput(where +
                             ": distortion is not supported (distortion_coeffs must be "
                             "zero: give undistorted tracks)");
        }
      }
    } else if (key == "intrinsics") {
      const std::vector<double> v = ParseList(value, 4, where, "intrinsics");
      world->camera.fx = v[0];
      world->camera.fy = v[1];
      world->camera.cx = v[2];
      world->camera.cy = v[3];
      has_intrinsics = true;
    } else if (key == "resolution") {
      const std::vector<double> v = ParseList(value, 2, where, "resolution");
      if (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]) || v[0] < 1 || v[1] < 1 ||
          v[0] > 1e6 || v[1] > 1e6) {
        throw InvalidInput(where + ": resolution must be two whole numbers in [1, 1e6]");
      }
      world->camera.width = static_cast<int>(v[0]);
      world->camera.height = static_cast<int>(v[1]);
      has_resolution = true;
    } else if (key == "timeshift_cam_imu") {
      if (core::ParseFinite(value, where, "timeshift_cam_imu") != 0.0) {
        throw InvalidInput(where +
                           ": timeshift_cam_imu must be 0 (tracks.csv times are IMU "
                           "times)");
      }
    }  // other keys (distortion_model, rostopic, ...) do not matter
    return true;
  });
  if (matrix_rows != 4) throw InvalidInput(path + ": no T_cam_imu with four rows");
  if (!has_intrinsics) throw InvalidInput(path + ": no intrinsics [fx, fy, cx, cy]");
  if (!has_resolution) throw InvalidInput(path + ": no resolution [width, height]");
  const core::Mat3& R = g_cb.R;
  if ((R * R.transpose() - core::Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
      R.determinant() < 0.0) {
    throw InvalidInput(path +
                       ": the rotation of T_cam_imu is not a rotation (R R^T != I within "
                       "1e-9, or det < 0)");
  }
  std::string why;
  if (!world->camera.IsValid(&why)) throw InvalidInput(path + ": " + why);
  // + 0.0 turns the -0 that inverting a zero translation gives back into the +0 it was.
  world->g_bc.R = R.transpose();
  world->g_bc.T = -(R.transpose() * g_cb.T) + Vec3::Zero();
}

/// imu.yaml: Kalibr's densities and update_rate 400.
ImuNoiseOptions ReadImuYaml(Reader* reader) {
  const std::string name = "imu.yaml";
  const std::string text = reader->Read(name, "the IMU noise densities, Kalibr's names");
  const std::string path = reader->Path(name);
  ImuNoiseOptions o;
  std::map<std::string, double*> fields = {
      {"accelerometer_noise_density", &o.accelerometer_noise_density},
      {"accelerometer_random_walk", &o.accelerometer_random_walk},
      {"gyroscope_noise_density", &o.gyroscope_noise_density},
      {"gyroscope_random_walk", &o.gyroscope_random_walk}};
  std::map<std::string, bool> seen;
  core::ForEachLine(text, [&](std::string_view line, int number) {
    const std::string where = path + ":" + std::to_string(number);
    std::string_view key, value;
    int indent = 0;
    if (!SplitYamlLine(line, &key, &value, &indent) || key.empty()) return true;
    const std::string k(key);
    if (k == "update_rate") {
      const double rate = core::ParseFinite(value, where, "update_rate");
      if (rate != 400.0) {
        throw InvalidInput(where + ": update_rate " + core::Excerpt(value) +
                           " Hz: viomc's IMU rate is a fixed 400 Hz");
      }
      seen[k] = true;
    } else if (fields.count(k)) {
      const double v = core::ParseFinite(value, where, k.c_str());
      if (v < 0.0) throw InvalidInput(where + ": " + k + " must be >= 0");
      *fields[k] = v;
      seen[k] = true;
    }
    return true;
  });
  for (const char* k : {"accelerometer_noise_density", "accelerometer_random_walk",
                        "gyroscope_noise_density", "gyroscope_random_walk", "update_rate"}) {
    if (!seen[k]) throw InvalidInput(path + ": no " + k);
  }
  return o;
}

/// One ground-truth row: pose and velocity into the sample; the biases must be zero.
void CheckZeroBiases(const double* b, const std::string& where, const std::string& name) {
  for (int i = 0; i < 6; ++i) {
    if (b[i] != 0.0) {
      throw InvalidInput(where +
                         ": the true bias is not zero, so imu.csv carries a trial's bias "
                         "and noise; --scenario takes the noise-free IMU and adds the "
                         "noise of imu.yaml itself (viomc simulate --noise-free writes "
                         "such a folder; zero " +
                         name + "'s bias columns otherwise)");
    }
  }
}

/// Reads a ground-truth file into the trajectory's truth: groundtruth_exact.csv (exact) or the
/// quaternion format of groundtruth.csv; `rows` 1 for start.csv, else every tick.
void ReadTruth(Reader* reader, const std::string& name, bool exact, bool start_only,
               std::vector<TrajectorySample>* trajectory) {
  const std::string text = reader->Read(name, "the ground truth");
  const std::string path = reader->Path(name);
  const size_t columns = exact ? 22 : 17;
  const std::string header = exact ? kExactGroundTruthHeader : kGroundTruthHeader;
  size_t k = 0;
  ForEachCsvRow(
      text, path, columns, header.c_str(), [&](const Fields& f, const std::string& where) {
        if (k >= (start_only ? 1 : trajectory->size())) {
          throw InvalidInput(where + (start_only ? ": start.csv holds one row, the state at t = 0"
                                                 : ": a row after tick " +
                                                       std::to_string(trajectory->size() - 1) +
                                                       ", the IMU's last (one row per tick 0..N)"));
        }
        TrajectorySample& s = (*trajectory)[k];
        const int64_t t_ns = core::ParseInteger(f[0], where, "timestamp_ns");
        if (t_ns != s.t_ns) {
          throw InvalidInput(where + ": timestamp " + Ns(t_ns) + " is not tick " +
                             std::to_string(k) + " at " + Ns(s.t_ns) +
                             " (one row per IMU tick 0..N)");
        }
        double v[22];
        for (size_t i = 1; i < columns; ++i) v[i] = core::ParseFinite(f[i], where, "value");
        s.T_sb = Vec3(v[1], v[2], v[3]);
        if (exact) {
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) s.R_sb(r, c) = v[4 + 3 * r + c];
          }
          if ((s.R_sb * s.R_sb.transpose() - core::Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
              s.R_sb.determinant() < 0.0) {
            throw InvalidInput(where + ": r_00..r_22 is not a rotation matrix (within 1e-9)");
          }
          s.V_sb = Vec3(v[13], v[14], v[15]);
          CheckZeroBiases(v + 16, where, name);
        } else {
          const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
          if (std::abs(q.norm() - 1.0) > 1e-6) {
            throw InvalidInput(where + ": quaternion is not of unit norm");
          }
          s.R_sb = q.normalized().toRotationMatrix();
          s.V_sb = Vec3(v[8], v[9], v[10]);
          CheckZeroBiases(v + 11, where, name);
        }
        ++k;
      });
  const size_t expected = start_only ? 1 : trajectory->size();
  if (k != expected) {
    throw InvalidInput(path + ": " + std::to_string(k) + " rows, expected " +
                       std::to_string(expected) +
                       (start_only ? " (the state at t = 0)"
                                   : " (one per IMU tick 0..N, the last the state after imu.csv's "
                                     "last sample)"));
  }
}

}  // namespace

ScenarioFolder ReadScenarioFolder(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InvalidInput(dir + ": is not a folder");
  }
  Reader reader;
  reader.dir = dir;
  ScenarioFolder out;
  World& world = out.world;
  ReadImu(&reader, &world.trajectory);
  const int64_t last_tick = static_cast<int64_t>(world.trajectory.size()) - 1;
  world.frames = ReadTracks(&reader, last_tick);
  ReadCamera(&reader, &world.options);
  out.imu = ReadImuYaml(&reader);
  if (reader.Exists("groundtruth_exact.csv")) {
    out.truth_file = "groundtruth_exact.csv";
    ReadTruth(&reader, out.truth_file, true, false, &world.trajectory);
    out.has_truth = true;
  } else if (reader.Exists("groundtruth.csv")) {
    out.truth_file = "groundtruth.csv";
    ReadTruth(&reader, out.truth_file, false, false, &world.trajectory);
    out.has_truth = true;
  } else {
    out.truth_file = "start.csv";
    ReadTruth(&reader, out.truth_file, false, true, &world.trajectory);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (size_t k = 1; k < world.trajectory.size(); ++k) {
      TrajectorySample& s = world.trajectory[k];
      s.R_sb = core::Mat3::Constant(nan);
      s.T_sb = s.V_sb = Vec3::Constant(nan);
    }
  }
  // As MakeWorldOnTrajectory sets it.
  world.options.trajectory.duration_s = core::ToSeconds(last_tick * core::kImuPeriodNs);
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx",
                static_cast<unsigned long long>(core::Fnv1a64(reader.hashed)));
  out.checksum = hex;
  out.files = reader.files;
  return out;
}

}  // namespace viomc::simulation
