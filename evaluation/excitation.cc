#include "evaluation/excitation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/errors.h"
#include "core/time.h"

namespace viomc::evaluation {
namespace {

/// sup_t |f_t x x| for a unit x, through |f x x|^2 = |f|^2 - (f . x)^2.
double SupCross(const std::vector<Vec3>& f, const Vec3& x) {
  double best = 0.0;
  for (const Vec3& v : f) {
    const double d = v.dot(x);
    best = std::max(best, v.squaredNorm() - d * d);
  }
  return std::sqrt(std::max(best, 0.0));
}

/// Two unit vectors spanning the plane orthogonal to the unit x.
std::pair<Vec3, Vec3> TangentBasis(const Vec3& x) {
  const Vec3 helper = std::abs(x.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 a = x.cross(helper).normalized();
  return {a, x.cross(a)};
}

/// The minimax model of a trust-region step: in tangent coordinates d (|d_i| <= radius), the
/// active functions are linear, h_t + g_t . d, and the step minimizing their max lies at a vertex
/// of their arrangement clipped to the box: a box corner, where two lines meet a box edge, or
/// where three are equal. Returns the best d and its model value.
std::pair<Eigen::Vector2d, double> MinimaxStep(const std::vector<double>& h,
                                               const std::vector<Eigen::Vector2d>& g,
                                               double radius) {
  const size_t n = h.size();
  auto model = [&](const Eigen::Vector2d& d) {
    double m = -1e300;
    for (size_t i = 0; i < n; ++i) m = std::max(m, h[i] + g[i].dot(d));
    return m;
  };
  std::pair<Eigen::Vector2d, double> best{Eigen::Vector2d::Zero(), model(Eigen::Vector2d::Zero())};
  auto consider = [&](const Eigen::Vector2d& d) {
    if (!(std::abs(d.x()) <= radius * (1 + 1e-12) && std::abs(d.y()) <= radius * (1 + 1e-12))) {
      return;
    }
    const double m = model(d);
    if (m < best.second) best = {d, m};
  };
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) consider(Eigen::Vector2d(sx * radius, sy * radius));
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      // (g_i - g_j) . d = h_j - h_i, met with the four box edges.
      const Eigen::Vector2d w = g[i] - g[j];
      const double c = h[j] - h[i];
      for (int axis = 0; axis < 2; ++axis) {
        const int other = 1 - axis;
        if (std::abs(w[other]) < 1e-300) continue;
        for (int s = -1; s <= 1; s += 2) {
          Eigen::Vector2d d;
          d[axis] = s * radius;
          d[other] = (c - w[axis] * d[axis]) / w[other];
          consider(d);
        }
      }
      for (size_t k = j + 1; k < n; ++k) {
        Eigen::Matrix2d A;
        A.row(0) = (g[i] - g[j]).transpose();
        A.row(1) = (g[i] - g[k]).transpose();
        const double det = A.determinant();
        if (std::abs(det) < 1e-300) continue;
        consider(A.inverse() * Eigen::Vector2d(h[j] - h[i], h[k] - h[i]));
      }
    }
  }
  return best;
}

/// Minimizes H(x) = max_t h_t(x), h_t = |f_t|^2 - (f_t . x)^2, on the unit sphere from x by a
/// trust-region method on the minimax model of the functions that can be the max within the
/// region. Returns sqrt(H) at the solution.
double Refine(const std::vector<Vec3>& f, Vec3* x, double value) {
  constexpr size_t kActive = 24;
  double radius = 0.05;
  double H = value * value;
  std::vector<std::pair<double, size_t>> reach(f.size());
  for (int iteration = 0; iteration < 300 && radius > 1e-13; ++iteration) {
    const auto [a, b] = TangentBasis(*x);
    // Candidates for the max within the region: the largest h_t + |grad h_t| radius.
    for (size_t t = 0; t < f.size(); ++t) {
      const double d = f[t].dot(*x);
      const double grad = 2.0 * std::abs(d) * f[t].norm();
      reach[t] = {f[t].squaredNorm() - d * d + grad * radius, t};
    }
    const size_t keep = std::min(kActive, f.size());
    std::partial_sort(reach.begin(), reach.begin() + keep, reach.end(),
                      [](const auto& p, const auto& q) { return p.first > q.first; });
    std::vector<double> h(keep);
    std::vector<Eigen::Vector2d> g(keep);
    for (size_t i = 0; i < keep; ++i) {
      const Vec3& v = f[reach[i].second];
      const double d = v.dot(*x);
      h[i] = v.squaredNorm() - d * d;
      const Vec3 grad = -2.0 * d * v;  // Euclidean gradient; its tangent part moves x
      g[i] = Eigen::Vector2d(grad.dot(a), grad.dot(b));
    }
    const auto [step, predicted] = MinimaxStep(h, g, radius);
    if (H - predicted <= 1e-15 * H) break;
    const Vec3 candidate = (*x + step.x() * a + step.y() * b).normalized();
    const double Hc = std::pow(SupCross(f, candidate), 2);
    const double ratio = (H - Hc) / (H - predicted);
    if (Hc < H) {
      *x = candidate;
      H = Hc;
      if (ratio > 0.75) radius = std::min(0.3, 2.0 * radius);
      if (ratio < 0.25) radius *= 0.5;
    } else {
      radius *= 0.25;
    }
  }
  return std::sqrt(H);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<Vec3> Difference(const std::vector<Vec3>& f, double dt) {
  std::vector<Vec3> d;
  if (f.size() < 2) return d;
  d.reserve(f.size() - 1);
  for (size_t k = 0; k + 1 < f.size(); ++k) d.push_back((f[k + 1] - f[k]) / dt);
  return d;
}

}  // namespace

double MinimumExcitation(const std::vector<Vec3>& f, Vec3* worst_direction, int grid) {
  if (f.empty()) {
    if (worst_direction) *worst_direction = Vec3::UnitZ();
    return 0.0;
  }
  grid = std::max(grid, 16);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  std::vector<std::pair<double, Vec3>> scored;
  scored.reserve(grid);
  for (int i = 0; i < grid; ++i) {
    const double z = (i + 0.5) / grid;
    const double r = std::sqrt(1.0 - z * z);
    const Vec3 x(r * std::cos(i * golden), r * std::sin(i * golden), z);
    scored.emplace_back(SupCross(f, x), x);
  }
  const size_t keep = std::min<size_t>(5, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + keep, scored.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  double best = scored[0].first;
  Vec3 best_x = scored[0].second;
  for (size_t i = 0; i < keep; ++i) {
    Vec3 x = scored[i].second;
    const double v = Refine(f, &x, scored[i].first);
    if (v < best) {
      best = v;
      best_x = x;
    }
  }
  if (worst_direction) *worst_direction = best_x;
  return best;
}

ExcitationSignals SignalsFromGroundTruth(const std::vector<core::NavState>& truth) {
  if (truth.size() < 4) throw core::InvalidInput("excitation needs at least 4 ground-truth states");
  ExcitationSignals s;
  s.dt_s = core::ToSeconds(truth[1].t_ns - truth[0].t_ns);
  std::vector<Vec3> alpha;
  for (size_t k = 0; k + 1 < truth.size(); ++k) {
    // The finite differences below assume one constant rate: stamps must step uniformly.
    if (truth[k + 1].t_ns - truth[k].t_ns != truth[1].t_ns - truth[0].t_ns ||
        truth[k + 1].t_ns <= truth[k].t_ns) {
      throw core::InvalidInput("ground-truth stamps " + std::to_string(k) + " and " +
                               std::to_string(k + 1) +
                               " are not one constant step apart as the first two are (" +
                               std::to_string(truth[1].t_ns - truth[0].t_ns) + " ns)");
    }
    const double dt = core::ToSeconds(truth[k + 1].t_ns - truth[k].t_ns);
    s.angular_velocity.push_back(core::Log(truth[k + 1].R_sb * truth[k].R_sb.transpose()) / dt);
    alpha.push_back((truth[k + 1].V_sb - truth[k].V_sb) / dt);
  }
  s.angular_acceleration = Difference(s.angular_velocity, s.dt_s);
  s.angular_jerk = Difference(s.angular_acceleration, s.dt_s);
  s.linear_jerk = Difference(alpha, s.dt_s);
  return s;
}

ExcitationReport AnalyzeExcitation(const ExcitationSignals& signals, double window_s,
                                   double hop_s) {
  if (!(window_s > 0.0 && hop_s > 0.0 && window_s <= 1e6 && hop_s <= 1e6)) {
    throw core::InvalidInput("--window and --hop must be in (0, 1e6] s");
  }
  ExcitationReport report;
  report.window_s = window_s;
  report.hop_s = hop_s;
  const struct {
    const char* name;
    const char* unit;
    const std::vector<Vec3>* f;
  } inputs[] = {{"angular_velocity", "rad/s", &signals.angular_velocity},
                {"angular_acceleration", "rad/s^2", &signals.angular_acceleration},
                {"angular_jerk", "rad/s^3", &signals.angular_jerk},
                {"linear_jerk", "m/s^3", &signals.linear_jerk}};
  const size_t window = std::max<size_t>(1, std::llround(window_s / signals.dt_s));
  const size_t hop = std::max<size_t>(1, std::llround(hop_s / signals.dt_s));
  for (const auto& in : inputs) {
    SignalExcitation e;
    e.name = in.name;
    e.unit = in.unit;
    e.whole = MinimumExcitation(*in.f, &e.worst_direction);
    for (size_t start = 0; start + window <= in.f->size(); start += hop) {
      const std::vector<Vec3> part(in.f->begin() + start, in.f->begin() + start + window);
      e.windows.push_back(MinimumExcitation(part, nullptr, 500));
    }
    if (!e.windows.empty()) {
      e.window_min = *std::min_element(e.windows.begin(), e.windows.end());
      e.window_max = *std::max_element(e.windows.begin(), e.windows.end());
      e.window_median = Median(e.windows);
    }
    report.signals.push_back(std::move(e));
  }
  return report;
}

std::string ExcitationReport::ToJson() const {
  nlohmann::ordered_json j;
  j["definition"] = "m(f:I) = inf_{|x|=1} sup_{t in I} |f(t) x x|, spatial frame";
  j["window_s"] = window_s;
  j["hop_s"] = hop_s;
  for (const SignalExcitation& e : signals) {
    nlohmann::ordered_json s;
    s["unit"] = e.unit;
    s["whole"] = e.whole;
    s["worst_direction"] = {e.worst_direction.x(), e.worst_direction.y(), e.worst_direction.z()};
    s["window_min"] = e.window_min;
    s["window_median"] = e.window_median;
    s["window_max"] = e.window_max;
    s["windows"] = e.windows;
    j["signals"][e.name] = s;
  }
  return j.dump(2) + "\n";
}

std::string ExcitationReport::BriefReport() const {
  std::ostringstream out;
  out.precision(4);
  out << "minimum excitation m(f:I)        whole     windows of " << window_s
      << " s: min / median / max\n";
  for (const SignalExcitation& e : signals) {
    out << "  " << e.name << std::string(22 - e.name.size(), ' ') << " " << std::setw(10) << e.whole
        << "   " << e.window_min << " / " << e.window_median << " / " << e.window_max << "  "
        << e.unit << "\n";
  }
  return out.str();
}

}  // namespace viomc::evaluation
