#pragma once
// The optimiser's Ipopt stage: from a realised grasp (accepted or not), solve the grasp NLP
// (grasp_nlp.h) for a larger ray-shooting margin, check the solution with the shared acceptance
// check, and when it fails because of a point the active set did not hold (or a moved touch
// point), extend the set there and solve again, a few times at most. A solution counts only when
// CheckAcceptance accepts it: feasibility in the NLP is never taken on trust.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "kinematics/hand_collision.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "opt/ipopt_backend.h"
#include "opt/margin_nlp.h"
#include "planning/acceptance.h"
#include "planning/internal/grasp_nlp.h"
#include "planning/internal/query_budget.h"
#include "planning/plan_result.h"
#include "quality/ray_shooting.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning::internal {

/// Settings of the Ipopt stage.
struct PolishSettings {
  opt::MarginSettings margin;  ///< Ipopt settings (wrench settings are filled per plan).
  GraspNlpSettings nlp;
  int max_refinements = 2;      ///< Solves after the first one, each with an extended active set.
  double tie_tolerance = 1e-6;  ///< Relative J tolerance within which a solution ties its start.
};

/// Outcome of one polish.
struct PolishOutcome {
  /// The accepted grasp of the first solve that passed the acceptance check (quality J,
  /// J_normalized, s, d by ray shooting; acceptance measures stored), set when its J is at least
  /// the start's up to `tie_tolerance` (relative): the caller ranks it (ties by ε).
  std::optional<PlannedGrasp> grasp;
  /// θ of that grasp.
  taxonomy::PreformVector theta;
  double start_J_normalized = -1;
  double end_J_normalized = -1;  ///< Of the last accepted solution (start when none).
  int solves = 0;
  int iterations = 0;
  long evaluations = 0;
  std::vector<opt::IpoptBackendDetails> details;
  std::string note;  ///< What happened, in a few words.
};

/// Runs the Ipopt stage for one plan (not thread-safe; one per plan).
class NlpPolisher {
 public:
  /// `self` gives the self-collision rows and acceptance's self check. All references outlive
  /// the polisher.
  NlpPolisher(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
              const quality::QualityOptions& quality, const AcceptanceOptions& acceptance,
              const kinematics::SelfCollisionChecker& self, const PolishSettings& settings,
              QueryBudget* budget, kinematics::HandData* data);

  /// Polishes the grasp `start` of `preform` at θ `theta` whose contacts have J_normalized
  /// `start_J_normalized`, with at most `max_evaluations` quality evaluations (besides the
  /// plan's budget).
  PolishOutcome Polish(const taxonomy::Preform& preform, const taxonomy::PreformVector& theta,
                       const PlannedGrasp& start, double start_J_normalized,
                       long max_evaluations = std::numeric_limits<long>::max());

 private:
  const meshes::ObjectModel& object_;
  const kinematics::HandModel& hand_;
  quality::QualityOptions quality_;
  AcceptanceOptions acceptance_;
  const kinematics::SelfCollisionChecker& self_;
  PolishSettings settings_;
  QueryBudget* budget_;
  kinematics::HandData* data_;
  quality::WrenchFrame frame_;
  quality::RayShootingWorkspace workspace_;
};

}  // namespace trigrasp::planning::internal
