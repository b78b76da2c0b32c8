#pragma once
// The optimiser's hand stage: one preform evaluation realised on the hand. Contacts by ray
// casting, force closure and J by ray shooting (one quality evaluation), then — only when the
// contacts are force closure and their J could beat the bound the caller gives (the realised
// grasp keeps the contacts, so its J is theirs) — the random planner's IK realisation
// (RealizeGrasp) and the shared acceptance check. The merit orders the outcomes for the
// searches: accepted J_normalized ∈ (0, 1] (a pruned point counts with its J_normalized, which
// is at most the bound) above rejected (-2, -1] (falling with the summed relative violation of
// the acceptance limits) above not force closure [-3, -2] above a missed ray (-4).

#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/acceptance.h"
#include "planning/internal/query_budget.h"
#include "planning/plan_result.h"
#include "planning/realize.h"
#include "quality/ray_shooting.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning::internal {

/// What one evaluation of the hand stage found.
struct HandEvaluation {
  enum class Outcome { kRayMissed, kNotForceClosure, kPruned, kRejected, kAccepted };
  Outcome outcome = Outcome::kRayMissed;
  double J = -1;             ///< Ray-shooting J of the contacts (contract §3).
  double J_normalized = -1;  ///< Its J_normalized.
  double merit = -4;         ///< See the file comment.
  /// The realised grasp (kRejected, kAccepted): quality J, J_normalized, s, d from ray shooting,
  /// acceptance measures stored.
  std::optional<PlannedGrasp> grasp;
  double ik_residual_m = 0;  ///< IK residual of the realisation (kRejected, kAccepted).
  AcceptanceReport report;   ///< The acceptance check of the realisation (kRejected, kAccepted).
  std::string reason;        ///< Why not accepted.
};

/// Asked before a force-closure sample above the bound is realised: true when a grasp with its
/// contacts and ray-shooting result could not change the caller's search, accepted or not; the
/// sample is then pruned like one below the bound.
using RealizeFilter = std::function<bool(const quality::RayShootingResult& rs,
                                         const taxonomy::PreformContacts& contacts)>;

/// Realises preform evaluations for one plan (not thread-safe; one per plan).
class HandStage {
 public:
  /// All references must outlive the stage. `acceptance` is the search check (bounded
  /// penetration, see AcceptanceOptions::exact_penetration).
  HandStage(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
            const kinematics::SelfCollisionChecker& self, const quality::QualityOptions& quality,
            const AcceptanceOptions& acceptance, const RealizeOptions& realize, QueryBudget* budget,
            kinematics::HandData* data);

  /// Evaluates θ of `preform`: realises it only when force closure and J_normalized > bound.
  /// Counts one quality evaluation unless the rays miss.
  HandEvaluation Evaluate(const taxonomy::Preform& preform, const taxonomy::PreformVector& theta,
                          double bound);

  /// Consulted by every later Evaluate (not for grasps realised by closing: they are realised to
  /// be scored).
  void set_filter(RealizeFilter filter) { filter_ = std::move(filter); }

  long realizations() const { return realizations_; }
  long ik_iterations() const { return ik_iterations_; }
  const quality::WrenchFrame& frame() const { return frame_; }

 private:
  double Violation(const AcceptanceReport& report) const;

  const meshes::ObjectModel& object_;
  const kinematics::HandModel& hand_;
  const kinematics::SelfCollisionChecker& self_;
  quality::QualityOptions quality_;
  AcceptanceOptions acceptance_;
  RealizeOptions realize_;
  QueryBudget* budget_;
  kinematics::HandData* data_;
  quality::WrenchFrame frame_;
  quality::RayShootingWorkspace workspace_;
  taxonomy::PreformContacts contacts_;
  RealizeFilter filter_;
  long realizations_ = 0;
  long ik_iterations_ = 0;
};

}  // namespace trigrasp::planning::internal
