#include "estimators/triangulation.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "core/validation.h"

namespace viomc::estimators {
namespace {

using core::Mat3;
using core::Pose;
using core::Vec2;
using core::Vec3;

constexpr double kPi = 3.14159265358979323846;

/// A unit vector orthogonal to the unit vector u.
Vec3 AnyOrthogonal(const Vec3& u) {
  // Cross with the axis along which u is smallest: the result is never short.
  Eigen::Index axis = 0;
  u.cwiseAbs().minCoeff(&axis);
  return u.cross(Vec3::Unit(axis)).normalized();
}

std::string Describe(const char* what, double value, const char* op, double limit) {
  std::ostringstream out;
  out << what << " " << core::FormatNumber(value) << " " << op << " " << core::FormatNumber(limit);
  return out.str();
}

void ThrowIfInvalid(const TriangulationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw core::InvalidInput("triangulation options: " + why);
}

}  // namespace

TriangulationOptions EstimatorTriangulationOptions(double min_parallax_deg, double min_depth,
                                                   double max_depth, double sigma_px, double fx) {
  TriangulationOptions options;
  options.min_parallax_rad = min_parallax_deg * M_PI / 180.0;
  options.min_depth = min_depth;
  options.max_depth = max_depth;
  options.max_angular_error_rad = std::clamp(5.0 * sigma_px / fx, 1e-4, M_PI / 2);
  return options;
}

bool TriangulationOptions::IsValid(std::string* why) const {
  if (!core::CheckRange("min_parallax_rad", min_parallax_rad, 0.0, kPi, why)) return false;
  if (min_parallax_rad >= kPi) {
    if (why) *why = "min_parallax_rad must be < pi";
    return false;
  }
  if (!core::CheckRange("max_angular_error_rad", max_angular_error_rad, 0.0, kPi / 2, why))
    return false;
  if (max_angular_error_rad <= 0.0) {
    if (why) *why = "max_angular_error_rad must be > 0";
    return false;
  }
  if (!core::CheckRange("max_depth", max_depth, 0.0, 1e12, why)) return false;
  if (!core::CheckRange("min_depth", min_depth, 0.0, max_depth, why)) return false;
  if (min_depth >= max_depth) {
    if (why) *why = "min_depth must be < max_depth";
    return false;
  }
  return true;
}

TwoViewTriangulation TriangulateTwoView(const Vec3& f_0, const Vec3& f_1, const Pose& g_01,
                                        const TriangulationOptions& options) {
  ThrowIfInvalid(options);
  TwoViewTriangulation out;
  auto fail = [&out](std::string reason) {
    out.ok = false;
    out.reason = std::move(reason);
    return out;
  };

  const double norm_0 = f_0.norm(), norm_1 = f_1.norm();
  if (!(std::isfinite(norm_0) && norm_0 > 0.0 && std::isfinite(norm_1) && norm_1 > 0.0))
    return fail("bearings must be finite and nonzero");
  const Vec3& T_01 = g_01.T;
  const double baseline = T_01.norm();
  if (!(std::isfinite(baseline) && g_01.R.allFinite())) return fail("pose must be finite");
  if (baseline <= 0.0) return fail("zero baseline: the point is unobservable");

  // Both rays in frame 0: X = l_0 a and X = T_01 + l_1 b.
  const Vec3 a = f_0 / norm_0;
  const Vec3 b = g_01.R * (f_1 / norm_1);

  // The epipolar plane normal n = E c, E an orthonormal basis of the plane orthogonal to T_01,
  // c the smallest-eigenvalue eigenvector of S = M^T M with M = [a^T E; b^T E].
  const Vec3 t_hat = T_01 / baseline;
  const Vec3 e1 = AnyOrthogonal(t_hat);
  const Vec3 e2 = t_hat.cross(e1);
  const double a1 = a.dot(e1), a2 = a.dot(e2), b1 = b.dot(e1), b2 = b.dot(e2);
  const double s11 = a1 * a1 + b1 * b1, s22 = a2 * a2 + b2 * b2, s12 = a1 * a2 + b1 * b2;
  // The largest-eigenvalue eigenvector of [[s11, s12], [s12, s22]] is at angle phi; the smallest
  // is orthogonal to it.
  const double phi = 0.5 * std::atan2(2.0 * s12, s11 - s22);
  const Vec3 n = -std::sin(phi) * e1 + std::cos(phi) * e2;

  const double n_a = n.dot(a), n_b = n.dot(b);
  const Vec3 a_in = a - n_a * n, b_in = b - n_b * n;
  const double a_in_norm = a_in.norm(), b_in_norm = b_in.norm();
  if (a_in_norm < 1e-12 || b_in_norm < 1e-12)
    return fail("a bearing is orthogonal to the optimal epipolar plane");
  const Vec3 a_c = a_in / a_in_norm, b_c = b_in / b_in_norm;
  out.f_0_corrected = a_c;
  out.f_1_corrected = g_01.R.transpose() * b_c;
  out.angular_error_0_rad = std::atan2(std::abs(n_a), a_in_norm);
  out.angular_error_1_rad = std::atan2(std::abs(n_b), b_in_norm);
  out.angular_error_rad = std::max(out.angular_error_0_rad, out.angular_error_1_rad);

  const Vec3 w = a_c.cross(b_c);
  const double w2 = w.squaredNorm();
  out.parallax_rad = std::atan2(std::sqrt(w2), a_c.dot(b_c));

  if (out.angular_error_rad > options.max_angular_error_rad)
    return fail(
        Describe("angular error (rad)", out.angular_error_rad, ">", options.max_angular_error_rad));
  if (out.parallax_rad < options.min_parallax_rad || w2 == 0.0)
    return fail(Describe("low parallax (rad)", out.parallax_rad, "<", options.min_parallax_rad));

  const double l_0 = T_01.cross(b_c).dot(w) / w2;
  const double l_1 = T_01.cross(a_c).dot(w) / w2;
  if (!(l_0 > 0.0)) return fail("cheirality: the point is behind camera 0");
  if (!(l_1 > 0.0)) return fail("cheirality: the point is behind camera 1");

  out.X_0 = 0.5 * (l_0 * a_c + (T_01 + l_1 * b_c));
  out.depth_0 = out.X_0.z();
  out.depth_1 = (g_01.R.transpose() * (out.X_0 - T_01)).z();
  for (const double depth : {out.depth_0, out.depth_1}) {
    if (depth < options.min_depth)
      return fail(Describe("depth (m)", depth, "<", options.min_depth));
    if (depth > options.max_depth)
      return fail(Describe("depth (m)", depth, ">", options.max_depth));
  }
  out.ok = true;
  out.reason.clear();
  return out;
}

TrackTriangulation TriangulateTrack(const std::vector<Observation>& observations,
                                    const core::PinholeCamera& camera,
                                    const TriangulationOptions& options) {
  ThrowIfInvalid(options);
  std::string why;
  if (!camera.IsValid(&why)) throw core::InvalidInput(why);
  TrackTriangulation out;
  if (observations.size() < 2) {
    out.reason = "a track needs at least 2 observations";
    return out;
  }
  // Measured rays in s; the pair with the smallest cosine has the largest parallax.
  std::vector<Vec3> rays_s;
  rays_s.reserve(observations.size());
  for (const Observation& o : observations)
    rays_s.push_back(o.g_sc.R * camera.Unproject(o.uv).normalized());
  double best_cos = 2.0;
  for (size_t i = 0; i < rays_s.size(); ++i) {
    for (size_t j = i + 1; j < rays_s.size(); ++j) {
      const double c = rays_s[i].dot(rays_s[j]);
      if (c < best_cos) {
        best_cos = c;
        out.index_0 = i;
        out.index_1 = j;
      }
    }
  }
  const Observation& o0 = observations[out.index_0];
  const Observation& o1 = observations[out.index_1];
  const Pose g_01 = o0.g_sc.Inverse() * o1.g_sc;
  out.pair = TriangulateTwoView(camera.Unproject(o0.uv), camera.Unproject(o1.uv), g_01, options);
  out.ok = out.pair.ok;
  out.reason = out.pair.reason;
  if (out.ok) out.X_s = o0.g_sc * out.pair.X_0;
  return out;
}

Vec3 PointToInverseDepth(const Vec3& X_a) {
  const double rho = 1.0 / X_a.z();
  return {X_a.x() * rho, X_a.y() * rho, rho};
}

Vec3 InverseDepthToPoint(const Vec3& inverse_depth, const Pose& g_sa, Mat3* d_X_s_d_inverse_depth) {
  const double alpha = inverse_depth.x(), beta = inverse_depth.y(), rho = inverse_depth.z();
  const double z = 1.0 / rho;
  const Vec3 X_a(alpha * z, beta * z, z);
  if (d_X_s_d_inverse_depth) {
    Mat3 d_X_a;
    d_X_a << z, 0.0, -alpha * z * z, 0.0, z, -beta * z * z, 0.0, 0.0, -z * z;
    *d_X_s_d_inverse_depth = g_sa.R * d_X_a;
  }
  return g_sa * X_a;
}

Vec2 ProjectInverseDepth(const Vec3& inverse_depth, const Pose& g_ia,
                         const core::PinholeCamera& camera,
                         Eigen::Matrix<double, 2, 3>* d_uv_d_inverse_depth) {
  const Vec3 m(inverse_depth.x(), inverse_depth.y(), 1.0);
  const Vec3 h = g_ia.R * m + inverse_depth.z() * g_ia.T;
  if (!d_uv_d_inverse_depth) return camera.Project(h);
  Eigen::Matrix<double, 2, 3> d_uv_d_h;
  const Vec2 uv = camera.Project(h, &d_uv_d_h);
  Mat3 d_h;
  d_h.col(0) = g_ia.R.col(0);
  d_h.col(1) = g_ia.R.col(1);
  d_h.col(2) = g_ia.T;
  *d_uv_d_inverse_depth = d_uv_d_h * d_h;
  return uv;
}

RefinedPoint RefineInverseDepth(const std::vector<Observation>& observations, size_t anchor,
                                const Vec3& initial_X_s, const core::PinholeCamera& camera,
                                double sigma_px, int max_iterations) {
  std::string why;
  if (!camera.IsValid(&why)) throw core::InvalidInput(why);
  if (observations.size() < 2)
    throw core::InvalidInput("RefineInverseDepth: needs at least 2 observations");
  if (anchor >= observations.size())
    throw core::InvalidInput("RefineInverseDepth: anchor index out of range");
  if (!(std::isfinite(sigma_px) && sigma_px > 0.0))
    throw core::InvalidInput("RefineInverseDepth: sigma_px must be finite and > 0");
  if (max_iterations < 1)
    throw core::InvalidInput("RefineInverseDepth: max_iterations must be >= 1");

  RefinedPoint out;
  const Pose& g_sa = observations[anchor].g_sc;
  const Pose g_as = g_sa.Inverse();
  std::vector<Pose> g_ia(observations.size());
  for (size_t i = 0; i < observations.size(); ++i) g_ia[i] = observations[i].g_sc.Inverse() * g_sa;

  const Vec3 X_a0 = g_as * initial_X_s;
  if (!(X_a0.allFinite() && X_a0.z() > 0.0)) {
    out.reason = "the initial point is not in front of the anchor camera";
    return out;
  }

  const double info = 1.0 / (sigma_px * sigma_px);
  // Cost (sum of squared pixel residuals) and, if asked, the normal equations; false when the
  // point is behind a camera (or rho <= 0), where the projection model does not hold.
  auto evaluate = [&](const Vec3& p, double* cost, Mat3* H, Vec3* g) {
    if (!(p.z() > 0.0)) return false;
    *cost = 0.0;
    if (H) H->setZero();
    if (g) g->setZero();
    Eigen::Matrix<double, 2, 3> J;
    for (size_t i = 0; i < observations.size(); ++i) {
      const Vec3 h = g_ia[i].R * Vec3(p.x(), p.y(), 1.0) + p.z() * g_ia[i].T;
      if (!(h.z() > 0.0)) return false;
      const Vec2 r = ProjectInverseDepth(p, g_ia[i], camera, H ? &J : nullptr) - observations[i].uv;
      *cost += r.squaredNorm();
      if (H) {
        *H += info * J.transpose() * J;
        *g += info * J.transpose() * r;
      }
    }
    return std::isfinite(*cost);
  };

  Vec3 p = PointToInverseDepth(X_a0);
  double cost = 0.0;
  Mat3 H;
  Vec3 g;
  if (!evaluate(p, &cost, &H, &g)) {
    out.reason = "the initial point is behind a camera";
    return out;
  }
  for (int iteration = 0; iteration < max_iterations && !out.converged; ++iteration) {
    const Eigen::LLT<Mat3> llt(H);
    if (llt.info() != Eigen::Success) {
      out.reason = "degenerate geometry: the normal matrix is singular";
      break;
    }
    const Vec3 delta = -llt.solve(g);
    const double predicted = delta.dot(H * delta);  // chi-square units
    if (!std::isfinite(predicted)) {
      out.reason = "degenerate geometry: non-finite step";
      break;
    }
    // Step halving: accept the first step that lowers the cost with the point in front.
    bool accepted = false;
    double step = 1.0;
    for (int halving = 0; halving < 20 && !accepted; ++halving, step *= 0.5) {
      const Vec3 trial = p + step * delta;
      double trial_cost = 0.0;
      if (evaluate(trial, &trial_cost, nullptr, nullptr) && trial_cost <= cost) {
        p = trial;
        cost = trial_cost;
        accepted = true;
      }
    }
    ++out.iterations;
    if (predicted < 1e-10) {
      out.converged = true;  // the step is far below the uncertainty, whether taken or not
    } else if (!accepted) {
      out.reason = "line search found no decrease";
      break;
    }
    evaluate(p, &cost, &H, &g);
  }
  if (!out.converged && out.reason.empty()) out.reason = "iteration limit reached";

  out.inverse_depth = p;
  Mat3 d_X_s_d_p;
  out.X_s = InverseDepthToPoint(p, g_sa, &d_X_s_d_p);
  out.rms_px = std::sqrt(cost / (2.0 * observations.size()));
  const Eigen::LLT<Mat3> llt(H);
  if (llt.info() == Eigen::Success) {
    out.covariance_inverse_depth = llt.solve(Mat3::Identity());
    out.covariance_X_s = d_X_s_d_p * out.covariance_inverse_depth * d_X_s_d_p.transpose();
  } else if (out.converged) {
    out.converged = false;
    out.reason = "degenerate geometry: the normal matrix is singular";
  }
  if (out.converged) out.reason.clear();
  return out;
}

}  // namespace viomc::estimators
