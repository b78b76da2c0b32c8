#include "planning/internal/nlp_polish.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace trigrasp::planning::internal {

NlpPolisher::NlpPolisher(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                         const quality::QualityOptions& quality,
                         const AcceptanceOptions& acceptance,
                         const kinematics::SelfCollisionChecker& self,
                         const PolishSettings& settings, QueryBudget* budget,
                         kinematics::HandData* data)
    : object_(object),
      hand_(hand),
      quality_(quality),
      acceptance_(acceptance),
      self_(self),
      settings_(settings),
      budget_(budget),
      data_(data),
      workspace_(taxonomy::kMaxPreformContacts, std::max(quality.cone_edges, 3)) {
  frame_.center = object.center();
  frame_.torque_scale = object.torque_scale();
  settings_.margin.wrench.friction = quality.friction;
  settings_.margin.wrench.cone_edges = quality.cone_edges;
  settings_.margin.wrench.center = frame_.center;
  settings_.margin.wrench.torque_scale = frame_.torque_scale;
  settings_.nlp.table = acceptance.table;
  settings_.nlp.z_table = acceptance.z_table;
}

PolishOutcome NlpPolisher::Polish(const taxonomy::Preform& preform,
                                  const taxonomy::PreformVector& theta, const PlannedGrasp& start,
                                  double start_J_normalized, long max_evaluations) {
  PolishOutcome out;
  out.start_J_normalized = out.end_J_normalized = start_J_normalized;
  GraspNlp nlp(object_, hand_, preform, &self_, settings_.nlp);
  // Every NLP evaluation is one quality evaluation of a contact set; none starts beyond the
  // budget (the solve then stops at its next iteration).
  nlp.set_on_evaluate([this, &out]() {
    budget_->Count();
    ++out.evaluations;
  });
  GraspConfiguration c;
  c.theta = theta;
  c.X_OH = start.X_OH;
  c.q = start.q;
  if (!nlp.SetStart(c)) {
    out.note = "rays miss at the start";
    return out;
  }
  opt::MarginSettings ms = settings_.margin;
  auto remaining = [&]() {
    return std::min(budget_->RemainingEvaluations(), max_evaluations - out.evaluations);
  };
  ms.stop = [&]() { return !budget_->Left() || remaining() < 1; };
  Eigen::VectorXd z = nlp.Params(nlp.Configuration(nlp.Params(c)));
  // J of the start (force closure: J_normalized = J / (1 + J)) and the least J a solution keeps.
  const double start_J = start_J_normalized >= 1 ? std::numeric_limits<double>::infinity()
                                                 : start_J_normalized / (1 - start_J_normalized);
  const double keep_J = std::isinf(start_J) ? start_J : start_J - settings_.tie_tolerance * start_J;
  for (int round = 0; round <= settings_.max_refinements; ++round) {
    if (!budget_->Left() || remaining() < 2) {
      out.note += out.note.empty() ? "budget" : "; budget";
      break;
    }
    ms.time_limit_s = std::max(0.0, budget_->RemainingSeconds());
    const opt::MarginSolution sol = opt::IpoptBackend::Solve(&nlp, ms, z);
    ++out.solves;
    out.iterations += sol.details.iterations;
    out.details.push_back(sol.details);
    if (!sol.solved || !sol.z.allFinite()) {
      out.note += (out.note.empty() ? "" : "; ") + sol.details.status_name;
      break;
    }
    // The best iterate the rows held at (Ipopt's last one may be worse), else the last one.
    const Eigen::VectorXd& z_end = sol.best_feasible_z.size() > 0 ? sol.best_feasible_z : sol.z;
    PlannedGrasp g;
    if (!nlp.GraspAt(z_end, &g)) {
      out.note += out.note.empty() ? "rays miss" : "; rays miss";
      break;
    }
    const std::vector<quality::Contact> cs = QualityContacts(g);
    const quality::RayShootingResult rs =
        quality::RayShoot(cs.data(), static_cast<int>(cs.size()), quality_, frame_, &workspace_);
    g.quality.force_closure = rs.force_closure;
    g.quality.J = rs.J;
    g.quality.J_normalized = rs.J_normalized;
    g.quality.s = rs.s;
    g.quality.d = rs.d;
    const AcceptanceReport rep = CheckAcceptance(object_, hand_, self_, g, acceptance_, data_);
    if (rep.accepted) {
      out.end_J_normalized = rs.J_normalized;
      if (rs.force_closure && rs.J >= keep_J) {
        StoreAcceptanceMeasures(rep, &g);
        out.theta = nlp.Configuration(z_end).theta;
        out.grasp = std::move(g);
        out.note += out.note.empty() ? "accepted" : "; accepted";
      } else {
        out.note += out.note.empty() ? "accepted, lower J" : "; accepted, lower J";
      }
      break;
    }
    out.note += (out.note.empty() ? "rejected: " : "; rejected: ") + rep.reason;
    // A point outside the active set, or a touch point that moved: extend and solve again from
    // the solution.
    if (nlp.ExtendActiveSet(z_end) == 0) break;
    z = z_end;
  }
  return out;
}

}  // namespace trigrasp::planning::internal
