#include "estimators/swf/marginalization.h"

#include <Eigen/Dense>
#include <algorithm>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "core/so3.h"
#include "estimators/factors/normal_equations.h"
#include "estimators/factors/pose_manifold.h"
#include "estimators/factors/schur_complement.h"
#include "estimators/triangulation.h"

namespace viomc::estimators::swf {

using factors::FactorRef;
using factors::NormalEquations;
using factors::PriorFactor;
using factors::Variable;

using core::Vec3;

Eigen::MatrixXd GaugeNullSpace(const Window& window, const std::vector<Variable>& variables,
                               const std::vector<std::vector<double>>& x) {
  std::unordered_map<const double*, const Landmark*> landmark_of;
  for (const auto& [track, l] : window.landmarks()) landmark_of[l->inverse_depth] = l.get();
  int dim = 0;
  for (const Variable& v : variables) dim += v.TangentSize();
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(dim, 4);
  const double eps = 1e-5;
  const core::Pose& g_bc = window.sensors().g_bc;
  for (int g = 0; g < 4; ++g) {
    int offset = 0;
    for (size_t k = 0; k < variables.size(); ++k) {
      const Variable& v = variables[k];
      const std::vector<double>& x0 = x[k];
      for (const double side : {1.0, -1.0}) {
        const core::Mat3 Rz = core::Exp(Vec3(0, 0, g == 3 ? side * eps : 0.0));
        Vec3 t = Vec3::Zero();
        if (g < 3) t(g) = side * eps;
        Eigen::VectorXd dx(v.TangentSize());
        if (v.is_pose) {
          const core::Pose p = factors::GetPose(x0.data());
          std::vector<double> moved = x0;
          factors::SetPose(Rz * p.R, Rz * p.T + t, moved.data());
          factors::PoseManifold().Minus(moved.data(), x0.data(), dx.data());
        } else if (v.size == factors::kMotionSize) {
          dx.setZero();
          const Vec3 V = Rz * Eigen::Map<const Vec3>(x0.data());
          for (int i = 0; i < 3; ++i) dx(i) = V(i) - x0[i];
        } else {
          const Landmark* l = landmark_of.at(v.values);
          const core::Pose g_sa = factors::GetPose(l->anchor_pose) * g_bc;
          const Vec3 X_s = InverseDepthToPoint(Eigen::Map<const Vec3>(x0.data()), g_sa);
          const Vec3 moved_inverse_depth = PointToInverseDepth(g_sa.Inverse() * (Rz * X_s + t));
          for (int i = 0; i < 3; ++i) dx(i) = moved_inverse_depth(i) - x0[i];
        }
        N.block(offset, g, v.TangentSize(), 1) += 0.5 * side / eps * dx;
      }
      offset += v.TangentSize();
    }
  }
  return N;
}

namespace {

/// The old prior p moved to the current values of its variables with its null space carried
/// (marginalization.h, "Transporting the prior's null space"); nullptr when it cannot be
/// evaluated there.
std::unique_ptr<PriorFactor> TransportedPrior(const Window& window, const PriorFactor& p) {
  std::vector<std::vector<double>> x_lin;
  for (const Variable& v : p.variables()) x_lin.emplace_back(v.values, v.values + v.size);
  const Eigen::MatrixXd N_old = GaugeNullSpace(window, p.variables(), p.x0());
  const Eigen::MatrixXd N_new = GaugeNullSpace(window, p.variables(), x_lin);
  // N^+ = (N^T N)^-1 N^T; its four columns are independent (a translation and a rotation
  // about gravity move the poses independently).
  const Eigen::MatrixXd N_plus = (N_new.transpose() * N_new).ldlt().solve(N_new.transpose());
  const Eigen::MatrixXd J = p.J() + p.J() * (N_old - N_new) * N_plus;
  Eigen::VectorXd r(p.J().rows());
  const std::vector<double*> blocks = p.Blocks();
  if (!p.Evaluate(blocks.data(), r.data(), nullptr) || !J.allFinite() || !r.allFinite()) {
    return nullptr;
  }
  return std::make_unique<PriorFactor>(p.variables(), J, r);  // x0: the values now
}

}  // namespace

Marginalized MarginalizeOldestKeepingLandmarks(Window* window, bool first_estimates,
                                               bool first_estimate_landmarks,
                                               bool transport_null_space) {
  return MarginalizeStateKeepingLandmarks(window, 0, first_estimates, first_estimate_landmarks,
                                          transport_null_space);
}

Marginalized MarginalizeStateKeepingLandmarks(Window* window, size_t index, bool first_estimates,
                                              bool first_estimate_landmarks,
                                              bool transport_null_space) {
  Marginalized out;
  const auto& states = window->states();
  State& o = *states[index];
  const PriorFactor* prior = window->prior();
  std::unordered_set<const double*> in_prior;
  if (prior) {
    for (const Variable& v : prior->variables()) in_prior.insert(v.values);
  }
  std::vector<FactorRef> factors;
  window->AppendPrior(&factors);
  if (index > 0) window->AppendImu(index, &factors);
  if (index + 1 < states.size()) window->AppendImu(index + 1, &factors);
  std::vector<Variable> eliminated = {o.PoseVariable(), o.MotionVariable()};
  std::vector<Variable> kept_landmarks;
  for (const auto& [track, l] : window->landmarks()) {
    bool seen_in_o = false, seen_elsewhere = false;
    for (const Sighting& s : l->sightings) {
      if (s.state_id == o.id) {
        seen_in_o = true;
        factors.push_back(window->SightingFactor(s));
      } else {
        seen_elsewhere = true;
      }
    }
    if (!seen_in_o && !in_prior.count(l->inverse_depth)) continue;
    if (seen_elsewhere) {
      kept_landmarks.push_back(l->Variable());
    } else {
      eliminated.push_back(l->Variable());
      out.eliminated.push_back(track);
    }
  }

  // The linearization point: the prior's variables at their x0 (first estimates).
  std::vector<std::pair<double*, std::vector<double>>> saved;
  if (first_estimates && prior) {
    for (size_t k = 0; k < prior->variables().size(); ++k) {
      const Variable& v = prior->variables()[k];
      const bool landmark = !v.is_pose && v.size == 3;
      if (landmark && !first_estimate_landmarks) continue;
      saved.emplace_back(v.values, std::vector<double>(v.values, v.values + v.size));
      std::copy(prior->x0()[k].begin(), prior->x0()[k].end(), v.values);
    }
  }
  // The old prior with its null space carried to this point (only its landmarks moved).
  std::unique_ptr<PriorFactor> transported;
  if (transport_null_space && first_estimates && !first_estimate_landmarks && prior) {
    transported = TransportedPrior(*window, *prior);
    if (transported) factors.front().cost = transported.get();  // AppendPrior put it first
  }
  // Factors that cannot be evaluated there (a point behind a camera) are left out.
  std::vector<FactorRef> usable;
  std::vector<double> r;
  for (const FactorRef& f : factors) {
    r.resize(f.cost->num_residuals());
    if (f.cost->Evaluate(f.blocks.data(), r.data(), nullptr)) usable.push_back(f);
  }
  std::unordered_set<const double*> touched;
  for (const FactorRef& f : usable) touched.insert(f.blocks.begin(), f.blocks.end());
  std::vector<Variable> dense = eliminated;
  for (size_t i = 0; i < states.size(); ++i) {
    if (i == index) continue;
    if (touched.count(states[i]->pose)) dense.push_back(states[i]->PoseVariable());
    if (touched.count(states[i]->motion)) dense.push_back(states[i]->MotionVariable());
  }
  for (const Variable& v : kept_landmarks) {
    if (touched.count(v.values)) dense.push_back(v);
  }
  NormalEquations eq;
  if (dense.size() > eliminated.size() && factors::BuildNormalEquations(usable, dense, {}, &eq)) {
    const NormalEquations reduced =
        factors::SchurComplement(eq, static_cast<int>(eliminated.size()));
    if (reduced.H.allFinite() && reduced.b.allFinite()) {
      out.prior = PriorFactor::FromNormalEquations(reduced);  // x0: the values now
    }
  }
  for (auto& [values, current] : saved) std::copy(current.begin(), current.end(), values);
  return out;
}

}  // namespace viomc::estimators::swf
