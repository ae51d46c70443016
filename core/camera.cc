#include "core/camera.h"

#include <cmath>

namespace viomc::core {

Vec2 PinholeCamera::Project(const Vec3& X_c, Eigen::Matrix<double, 2, 3>* d_uv_d_X_c) const {
  const double iz = 1.0 / X_c.z();
  const double x = X_c.x() * iz, y = X_c.y() * iz;
  if (d_uv_d_X_c) {
    *d_uv_d_X_c << fx * iz, 0.0, -fx * x * iz, 0.0, fy * iz, -fy * y * iz;
  }
  return {fx * x + cx, fy * y + cy};
}

Vec3 PinholeCamera::Unproject(const Vec2& uv) const {
  return {(uv.x() - cx) / fx, (uv.y() - cy) / fy, 1.0};
}

bool PinholeCamera::InImage(const Vec2& uv) const {
  return uv.x() >= 0.0 && uv.y() >= 0.0 && uv.x() < width && uv.y() < height;
}

bool PinholeCamera::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(std::isfinite(fx) && fx > 0.0 && std::isfinite(fy) && fy > 0.0))
    return fail("camera focal lengths must be finite and > 0");
  if (!(std::isfinite(cx) && std::isfinite(cy)))
    return fail("camera principal point must be finite");
  if (width < 1 || height < 1) return fail("camera width and height must be >= 1");
  return true;
}

}  // namespace viomc::core
