#include "planning/internal/hand_stage.h"

#include <algorithm>
#include <utility>

#include "planning/internal/plan_messages.h"

namespace trigrasp::planning::internal {

HandStage::HandStage(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                     const kinematics::SelfCollisionChecker& self,
                     const quality::QualityOptions& quality, const AcceptanceOptions& acceptance,
                     const RealizeOptions& realize, QueryBudget* budget, kinematics::HandData* data)
    : object_(object),
      hand_(hand),
      self_(self),
      quality_(quality),
      acceptance_(acceptance),
      realize_(realize),
      budget_(budget),
      data_(data),
      workspace_(kinematics::kNumPads, std::max(quality.cone_edges, 3)) {
  frame_.center = object.center();
  frame_.torque_scale = object.torque_scale();
}

HandEvaluation HandStage::Evaluate(const taxonomy::Preform& preform,
                                   const taxonomy::PreformVector& theta, double bound) {
  HandEvaluation e;
  if (preform.ComputeContacts(object_, theta, &contacts_) != taxonomy::PreformStatus::kOk) {
    e.reason = PreformFailureSentence(contacts_.status);
    return e;
  }
  // A grasp closed on the object is scored on what touches; any other keeps the preform's
  // contacts, so those are scored before the (costly) realisation.
  ScoredSample scored = SampleScore(object_, hand_, self_, preform, theta, contacts_, realize_,
                                    acceptance_, quality_, frame_, &workspace_, data_);
  if (scored.closed) {
    ++realizations_;
    ik_iterations_ += scored.ik.iterations;
  }
  const quality::RayShootingResult& rs = scored.rs;
  budget_->Count();
  e.J = rs.J;
  e.J_normalized = rs.J_normalized;
  if (!rs.force_closure) {
    e.outcome = HandEvaluation::Outcome::kNotForceClosure;
    e.merit = -3.0 + 0.5 * (rs.J_normalized + 1.0);  // [-3, -2]
    e.reason = "the contacts are not force closure";
    return e;
  }
  if (!(rs.J_normalized > bound)) {
    e.outcome = HandEvaluation::Outcome::kPruned;
    e.merit = rs.J_normalized;
    e.reason = "J not above the best accepted";
    return e;
  }
  if (!scored.closed && filter_ && filter_(rs, contacts_)) {
    e.outcome = HandEvaluation::Outcome::kPruned;
    e.merit = rs.J_normalized;
    e.reason = "cannot rank among the best accepted grasps";
    return e;
  }
  kinematics::IkResult& ik = scored.ik;
  if (!scored.closed) {
    scored.closed = RealizeGrasp(hand_, preform, theta, contacts_, realize_, data_, &ik);
    ++realizations_;
    ik_iterations_ += ik.iterations;
  }
  PlannedGrasp g = std::move(*scored.closed);
  e.ik_residual_m = ik.max_residual_m;
  g.quality.force_closure = true;
  g.quality.J = rs.J;
  g.quality.J_normalized = rs.J_normalized;
  g.quality.s = rs.s;
  g.quality.d = rs.d;
  const AcceptanceReport rep = CheckAcceptance(object_, hand_, self_, g, acceptance_, data_);
  StoreAcceptanceMeasures(rep, &g);
  e.report = rep;
  if (rep.accepted) {
    e.outcome = HandEvaluation::Outcome::kAccepted;
    e.merit = rs.J_normalized;
  } else {
    e.outcome = HandEvaluation::Outcome::kRejected;
    e.merit = -2.0 + 0.9 / (1.0 + Violation(rep)) + 0.1 * rs.J_normalized;  // (-2, -1]
    e.reason = rep.reason;
  }
  e.grasp = std::move(g);
  return e;
}

// Σ over the acceptance limits of max(0, measured / limit − 1) (+1 for joints off limits).
double HandStage::Violation(const AcceptanceReport& rep) const {
  auto excess = [](double measured, double limit) {
    return std::max(0.0, measured / std::max(limit, 1e-6) - 1.0);
  };
  double v = excess(rep.max_reach_error_m, acceptance_.max_reach_error_m) +
             excess(rep.max_surface_distance_m, acceptance_.max_surface_distance_m) +
             excess(rep.max_penetration_m, acceptance_.max_penetration_m);
  if (acceptance_.table)
    v += excess(-rep.min_table_clearance_m, acceptance_.max_table_penetration_m);
  if (!rep.limits_ok) v += 1.0;
  return v;
}

}  // namespace trigrasp::planning::internal
