#include "estimators/swf/marginalization.h"

#include <algorithm>
#include <unordered_set>
#include <utility>

#include "estimators/factors/normal_equations.h"
#include "estimators/factors/schur_complement.h"

namespace viomc::estimators::swf {

using factors::FactorRef;
using factors::NormalEquations;
using factors::PriorFactor;
using factors::Variable;

Marginalized MarginalizeOldestKeepingLandmarks(Window* window, bool first_estimates,
                                               bool first_estimate_landmarks) {
  return MarginalizeStateKeepingLandmarks(window, 0, first_estimates, first_estimate_landmarks);
}

Marginalized MarginalizeStateKeepingLandmarks(Window* window, size_t index, bool first_estimates,
                                              bool first_estimate_landmarks) {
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
