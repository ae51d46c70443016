#include "core/tum_io.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string_view>

#include "core/errors.h"
#include "core/text_io.h"

namespace viomc::core {
namespace {

/// The largest position coordinate a TUM file may hold, m.
constexpr double kMaxCoordinateM = 1e9;

/// A position coordinate as read: its value, its text and its column's name (for messages).
struct Coordinate {
  double value;
  std::string_view text;
  const char* column;
};

/// Appends the pose of the line `where` whose columns were read as finite numbers (t in seconds),
/// with the checks every pose file gets: each coordinate within 1e9 m, a quaternion of non-zero
/// finite norm (normalized here, as evo does), and a time not before the previous pose's (equal
/// stamps are accepted). Throws InvalidInput("WHERE: why") otherwise.
void AppendPose(const std::string& where, double t_s, const Coordinate (&position)[3],
                Eigen::Quaterniond q, std::vector<StampedPose>* poses) {
  // Metrics square and sum positions: a coordinate this large would overflow them to inf.
  for (const Coordinate& c : position) {
    if (std::abs(c.value) > kMaxCoordinateM) {
      throw InvalidInput(where + ": " + c.column + " '" + Excerpt(c.text) + "' is beyond 1e9 m");
    }
  }
  const double norm = q.norm();
  if (!(norm > 1e-12)) throw InvalidInput(where + ": the quaternion has zero norm");
  // Finite components near the double range (1e308) square to inf: no rotation to read.
  if (!std::isfinite(norm)) throw InvalidInput(where + ": the quaternion's norm overflows");
  q.coeffs() /= norm;
  if (!poses->empty() && t_s < poses->back().t_s) {
    throw InvalidInput(where + ": time stamp goes backwards (previous line has a later one)");
  }
  StampedPose p;
  p.t_s = t_s;
  p.g.T = Vec3(position[0].value, position[1].value, position[2].value);
  p.g.R = q.toRotationMatrix();
  poses->push_back(p);
}

}  // namespace

std::string FormatTum(const std::vector<StampedPose>& poses) {
  std::string out;
  out.reserve(poses.size() * 120);
  for (const StampedPose& p : poses) {
    Eigen::Quaterniond q(p.g.R);
    q.normalize();
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    const double values[8] = {p.t_s, p.g.T.x(), p.g.T.y(), p.g.T.z(), q.x(), q.y(), q.z(), q.w()};
    for (int i = 0; i < 8; ++i) {
      if (i) out += ' ';
      AppendNumber(&out, values[i]);
    }
    out += '\n';
  }
  return out;
}

std::vector<StampedPose> ParseTum(const std::string& text, const std::string& name) {
  std::vector<StampedPose> poses;
  ForEachLine(text, [&](std::string_view line, int line_number) {
    const std::vector<std::string_view> fields = SplitFields(line, 0);
    if (fields.empty() || fields.front().front() == '#') return true;
    const std::string where = name + ":" + std::to_string(line_number);
    if (fields.size() != 8) {
      throw InvalidInput(where + ": expected 8 columns 't tx ty tz qx qy qz qw', got " +
                         std::to_string(fields.size()));
    }
    static const char* const kColumns[8] = {"t", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = ParseFinite(fields[i], where, kColumns[i]);
    AppendPose(where, v[0],
               {{v[1], fields[1], kColumns[1]},
                {v[2], fields[2], kColumns[2]},
                {v[3], fields[3], kColumns[3]}},
               Eigen::Quaterniond(v[7], v[4], v[5], v[6]), &poses);
    return true;
  });
  return poses;
}

std::vector<StampedPose> ReadTum(const std::string& path) { return ParseTum(ReadFile(path), path); }

namespace {

bool IsBlankOrComment(std::string_view line) {
  const size_t first = line.find_first_not_of(" \t\r");
  return first == std::string_view::npos || line[first] == '#';
}

/// True when the line looks like viomc's own groundtruth.csv header (quaternion x y z w).
bool IsViomcGroundTruthHeader(std::string_view line) {
  return line.find("q_x") != std::string_view::npos && line.find("q_w") != std::string_view::npos &&
         line.find("q_x") < line.find("q_w");
}

}  // namespace

std::vector<StampedPose> ParseEurocGroundTruth(const std::string& text, const std::string& name) {
  std::vector<StampedPose> poses;
  bool seen_content = false;
  ForEachLine(text, [&](std::string_view line, int line_number) {
    const std::string where = name + ":" + std::to_string(line_number);
    if (IsViomcGroundTruthHeader(line)) {
      throw InvalidInput(where +
                         ": this is viomc's groundtruth.csv (quaternion x y z w), not "
                         "EuRoC's (w x y z); give groundtruth.tum instead");
    }
    if (IsBlankOrComment(line)) return true;
    const std::vector<std::string_view> fields = SplitFields(line, ',');
    const bool first = !seen_content;
    seen_content = true;
    if (first) {  // a header line without '#': its first field is not a number
      const std::string_view f = fields.front();
      const size_t digit = f.find_first_of("0123456789");
      const size_t alpha = f.find_first_not_of(" \t0123456789+-.eE");
      if (alpha != std::string_view::npos && (digit == std::string_view::npos || alpha < digit)) {
        return true;
      }
    }
    if (fields.size() < 8) {
      throw InvalidInput(where +
                         ": expected at least 8 comma-separated columns 'timestamp_ns, px, "
                         "py, pz, qw, qx, qy, qz', got " +
                         std::to_string(fields.size()));
    }
    const long long ns = ParseInteger(fields[0], where, "timestamp_ns");
    static const char* const kColumns[7] = {"px", "py", "pz", "qw", "qx", "qy", "qz"};
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = ParseFinite(fields[i + 1], where, kColumns[i]);
    AppendPose(where, static_cast<double>(ns) / 1e9,
               {{v[0], fields[1], kColumns[0]},
                {v[1], fields[2], kColumns[1]},
                {v[2], fields[3], kColumns[2]}},
               Eigen::Quaterniond(v[3], v[4], v[5], v[6]), &poses);
    return true;
  });
  return poses;
}

bool ParsePoseFileFormat(std::string_view name, PoseFileFormat* format) {
  if (name == "auto") {
    *format = PoseFileFormat::kAuto;
  } else if (name == "tum") {
    *format = PoseFileFormat::kTum;
  } else if (name == "euroc") {
    *format = PoseFileFormat::kEuroc;
  } else {
    return false;
  }
  return true;
}

PoseFileFormat DetectPoseFileFormat(const std::string& text) {
  PoseFileFormat format = PoseFileFormat::kTum;
  ForEachLine(text, [&](std::string_view line, int) {
    if (IsBlankOrComment(line)) return true;
    if (line.find(',') != std::string_view::npos) format = PoseFileFormat::kEuroc;
    return false;
  });
  return format;
}

std::vector<StampedPose> ReadPoses(const std::string& path, PoseFileFormat format) {
  const std::string text = ReadFile(path);
  if (format == PoseFileFormat::kAuto) format = DetectPoseFileFormat(text);
  return format == PoseFileFormat::kEuroc ? ParseEurocGroundTruth(text, path)
                                          : ParseTum(text, path);
}

}  // namespace viomc::core
