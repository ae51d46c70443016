#include "estimators/ekf/feature_insertion.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "estimators/ekf/ekf_measurement.h"

namespace viomc::estimators::ekf {

namespace {

/// Sum of squared residuals at p, and J^T J, J^T r of the feature columns if asked for;
/// false when a view fails.
bool Normal(const std::vector<InsertionView>& views, const core::Pose& g_sbr,
            const core::Pose& g_bc, const core::PinholeCamera& camera, double min_depth,
            const core::Vec3& p, double* cost, Mat3* JtJ = nullptr, Vec3* Jtr = nullptr) {
  *cost = 0.0;
  if (JtJ) JtJ->setZero();
  if (Jtr) Jtr->setZero();
  for (const InsertionView& v : views) {
    core::Vec2 uv;
    FeatureJacobians J;
    if (!PredictFeature(p, g_sbr, v.g_sb, g_bc, camera, &uv, JtJ ? &J : nullptr, min_depth)) {
      return false;
    }
    const core::Vec2 r = v.uv - uv;
    *cost += r.squaredNorm();
    if (JtJ) {
      *JtJ += J.d_uv_d_feature.transpose() * J.d_uv_d_feature;
      *Jtr += J.d_uv_d_feature.transpose() * r;
    }
  }
  return true;
}

}  // namespace

bool RefineFeature(const std::vector<InsertionView>& views, const core::Pose& g_sbr,
                   const core::Pose& g_bc, const core::PinholeCamera& camera, double min_depth,
                   core::Vec3* p) {
  constexpr int kMaxIterations = 10;
  double lambda = 1e-3, cost = 0.0;
  Mat3 JtJ;
  Vec3 Jtr;
  if (!Normal(views, g_sbr, g_bc, camera, min_depth, *p, &cost, &JtJ, &Jtr)) return false;
  for (int k = 0; k < kMaxIterations; ++k) {
    Mat3 A = JtJ;
    A.diagonal() *= 1.0 + lambda;
    const Vec3 step = A.ldlt().solve(Jtr);
    const Vec3 next = *p + step;
    double next_cost = 0.0;
    Mat3 next_JtJ;
    Vec3 next_Jtr;
    if (step.allFinite() &&
        Normal(views, g_sbr, g_bc, camera, min_depth, next, &next_cost, &next_JtJ, &next_Jtr) &&
        next_cost < cost) {
      *p = next;
      cost = next_cost;
      JtJ = next_JtJ;
      Jtr = next_Jtr;
      lambda *= 0.1;
      if (step.norm() < 1e-10) break;
    } else {
      lambda *= 10.0;
    }
  }
  return p->allFinite();
}

bool LinearizeViews(const std::vector<InsertionView>& views, const Group& anchor,
                    const core::Pose& g_bc, const core::PinholeCamera& camera, double min_depth,
                    const core::Vec3& p, int n, bool first_estimates, Eigen::MatrixXd* H_x,
                    Eigen::Matrix<double, Eigen::Dynamic, 3>* H_f, Eigen::VectorXd* r) {
  const int rows = 2 * static_cast<int>(views.size());
  H_x->setZero(rows, n);
  H_f->resize(rows, 3);
  r->resize(rows);
  for (size_t i = 0; i < views.size(); ++i) {
    const InsertionView& v = views[i];
    core::Vec2 uv;
    FeatureJacobians J;
    if (!PredictFeature(p, anchor.g_sb, v.g_sb, g_bc, camera, &uv, first_estimates ? nullptr : &J,
                        min_depth)) {
      return false;
    }
    core::Vec2 uv_fej;
    if (first_estimates &&
        !PredictFeature(p, anchor.g_sb_fej, v.g_sb_fej, g_bc, camera, &uv_fej, &J, min_depth)) {
      return false;
    }
    const int row = 2 * static_cast<int>(i);
    H_x->block<2, 6>(row, v.column) += J.d_uv_d_pose;
    H_x->block<2, 6>(row, anchor.index) += J.d_uv_d_group;
    H_x->block<2, 6>(row, kExtrinsicsOffset) += J.d_uv_d_extrinsics;
    H_f->middleRows<2>(row) = J.d_uv_d_feature;
    r->segment<2>(row) = v.uv - uv;
  }
  return true;
}

}  // namespace viomc::estimators::ekf
