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
  std::string_view all(text);
  if (all.substr(0, 3) == "\xEF\xBB\xBF") all.remove_prefix(3);  // a UTF-8 byte-order mark
  size_t start = 0;
  int line_number = 0;
  while (start < all.size()) {
    size_t end = all.find('\n', start);
    if (end == std::string_view::npos) end = all.size();
    const std::string_view line = all.substr(start, end - start);
    start = end + 1;
    ++line_number;
    const std::vector<std::string_view> fields = SplitFields(line, 0);
    if (fields.empty() || fields.front().front() == '#') continue;
    const std::string where = name + ":" + std::to_string(line_number);
    if (fields.size() != 8) {
      throw InvalidInput(where + ": expected 8 columns 't tx ty tz qx qy qz qw', got " +
                         std::to_string(fields.size()));
    }
    static const char* const kColumns[8] = {"t", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = ParseFinite(fields[i], where, kColumns[i]);
    // Metrics square and sum positions: a coordinate this large would overflow them to inf.
    for (int i = 1; i < 4; ++i) {
      if (std::abs(v[i]) > kMaxCoordinateM) {
        throw InvalidInput(where + ": " + kColumns[i] + " '" + Excerpt(fields[i]) +
                           "' is beyond 1e9 m");
      }
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    const double norm = q.norm();
    if (!(norm > 1e-12) || !std::isfinite(norm)) {
      throw InvalidInput(where + ": the quaternion has zero norm");
    }
    q.coeffs() /= norm;
    if (!poses.empty() && v[0] < poses.back().t_s) {
      throw InvalidInput(where + ": time stamp goes backwards (previous line has a later one)");
    }
    StampedPose p;
    p.t_s = v[0];
    p.g.T = Vec3(v[1], v[2], v[3]);
    p.g.R = q.toRotationMatrix();
    poses.push_back(p);
  }
  return poses;
}

std::vector<StampedPose> ReadTum(const std::string& path) { return ParseTum(ReadFile(path), path); }

}  // namespace viomc::core
