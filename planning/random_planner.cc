#include "planning/random_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "kinematics/hand_data.h"
#include "planning/grasp_set.h"
#include "planning/internal/plan_messages.h"
#include "planning/internal/query_budget.h"
#include "planning/realize.h"
#include "quality/ray_shooting.h"

namespace trigrasp::planning {
namespace {

std::string Format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), fmt, a, b, c);
  return buf;
}

}  // namespace

bool RandomPlannerOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (trials_per_type < 1) return fail("trials_per_type must be >= 1");
  if (max_rounds < 1) return fail("max_rounds must be >= 1");
  if (!(perturbation > 0 && perturbation <= 1)) return fail("perturbation must be in (0, 1]");
  if (!std::isfinite(j_threshold) || j_threshold < 0) {
    return fail("j_threshold must be finite and >= 0");
  }
  if (closing_realizations_per_grasp < 0 || closing_only_realizations_per_grasp < 0) {
    return fail("closing realisations per grasp must be >= 0");
  }
  std::string sub;
  if (!ik.IsValid(&sub)) return fail("ik." + sub);
  if (!preform.IsValid(&sub)) return fail("preform." + sub);
  return true;
}

PlanResult PlanRandom(const PlanRequest& request, const RandomPlannerOptions& options) {
  internal::QueryBudget budget(request.budget);
  std::string error;
  if (!request.IsValid(&error)) throw std::invalid_argument(error);
  if (!options.IsValid(&error)) throw std::invalid_argument("random planner: " + error);
  const meshes::ObjectModel& object = *request.object;
  const kinematics::HandModel& hand = *request.hand;

  // Step 1 happened outside (the virtual primitive); the taxonomy gives the types (Table 2).
  const std::vector<taxonomy::GraspType> types = request.GraspTypesToTry();
  const taxonomy::HandLayout layout = taxonomy::ComputeHandLayout(hand);
  std::vector<std::vector<taxonomy::Preform>> preforms;
  for (taxonomy::GraspType type : types) {
    preforms.push_back(
        taxonomy::MakePreforms(request.virtual_primitive, {type}, layout, options.preform));
  }

  std::mt19937_64 rng(request.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  kinematics::HandData data(hand);
  const kinematics::SelfCollisionChecker self = MakeAcceptanceSelfChecker(hand);
  quality::RayShootingWorkspace workspace(kinematics::kNumPads,
                                          std::max(request.quality.cone_edges, 3));
  quality::WrenchFrame frame;
  frame.center = object.center();
  frame.torque_scale = object.torque_scale();
  RealizeOptions realize;
  realize.ik = options.ik;
  // A realisation by closing takes many steps: it ends with the time limit, like the search.
  if (budget.has_time_limit()) realize.stop = [&budget]() { return !budget.TimeLeft(); };
  AcceptanceOptions search_acceptance = request.acceptance;
  search_acceptance.exact_penetration = false;     // exact measures of the final grasp only
  search_acceptance.stop_at_first_failure = true;  // a rejected candidate needs only its reason

  PlanResult result;
  if (std::string why; TooSmallForAcceptance(object, request.acceptance, &why)) {
    result.status = PlanStatus::kUnreachable;
    result.message = why;
    result.stats.time_ms = budget.ElapsedMs();
    return result;
  }
  bool time_out = false;
  bool any_force_closure = false;
  bool any_contacts = false;
  std::string last_ray_failure;         // why the last preform gave no contacts
  std::string last_acceptance_failure;  // why the last realised grasp was rejected
  internal::ClosestRejection closest;   // the rejected realisation nearest to acceptance
  // Every accepted grasp goes to the set; the search ends when it holds K grasps with
  // J >= j_threshold (K = 1: the first such grasp, the paper's Step 5), or the budget ends.
  GraspCollector set(request.num_grasps, request.diversity);
  auto done = [&]() { return set.full() && set.grasps().back().quality.J >= options.j_threshold; };
  const long max_rounds = static_cast<long>(options.max_rounds) * request.num_grasps;
  bool closing_only = true;
  for (const std::vector<taxonomy::Preform>& variants : preforms) {
    for (const taxonomy::Preform& p : variants) {
      closing_only = closing_only && RealizesByClosing(hand, p);
    }
  }
  const long closing_cap =
      budget.has_time_limit()
          ? std::numeric_limits<long>::max()
          : static_cast<long>(closing_only ? options.closing_only_realizations_per_grasp
                                           : options.closing_realizations_per_grasp) *
                request.num_grasps;
  long closings = 0;
  double best_accepted_jn = -std::numeric_limits<double>::infinity();

  // The same stopping rule and evaluation count as the optimiser (internal::QueryBudget).
  auto budget_left = [&]() {
    if (!budget.TimeLeft()) {
      time_out = true;
      return false;
    }
    return budget.EvaluationsLeft();
  };

  taxonomy::PreformContacts contacts;
  for (long round = 0; round < max_rounds && !done() && budget_left(); ++round) {
    for (std::size_t ti = 0; ti < types.size() && !done() && budget_left(); ++ti) {
      // Step 2: a random variant and a random theta within the bounds.
      const std::vector<taxonomy::Preform>& variants = preforms[ti];
      const taxonomy::Preform& preform = variants[std::min<std::size_t>(
          variants.size() - 1, static_cast<std::size_t>(unit(rng) * variants.size()))];
      if (closings >= closing_cap && RealizesByClosing(hand, preform)) continue;
      const taxonomy::PreformVector lo = preform.lower(), hi = preform.upper();
      taxonomy::PreformVector theta(preform.num_params());
      for (int k = 0; k < theta.size(); ++k) theta[k] = lo[k] + unit(rng) * (hi[k] - lo[k]);
      ++result.stats.seeds_tried;
      taxonomy::PreformVector best_theta = theta;
      double best_score = -std::numeric_limits<double>::infinity();

      for (int trial = 0; trial < options.trials_per_type && budget_left(); ++trial) {
        if (trial > 0) {
          // Step 5: perturb the best theta of this chain slightly.
          for (int k = 0; k < theta.size(); ++k) {
            theta[k] = best_theta[k] + options.perturbation * (hi[k] - lo[k]) * gauss(rng);
          }
          theta = preform.Clamp(theta);
        }
        // Step 3: finger-prints -> contacts on the real mesh.
        double score;
        if (preform.ComputeContacts(object, theta, &contacts) != taxonomy::PreformStatus::kOk) {
          score = -4.0;
          last_ray_failure = internal::PreformFailureSentence(contacts.status);
        } else {
          any_contacts = true;
          // Step 4: force closure and J by ray shooting, on the preform's contacts (the realised
          // grasp keeps them) or, for a grasp closed on the object, on what touches.
          ScoredSample scored =
              SampleScore(object, hand, self, preform, theta, contacts, realize, search_acceptance,
                          request.quality, frame, &workspace, &data);
          result.stats.solver_iterations += scored.ik.iterations;
          if (scored.closed) ++closings;
          const quality::RayShootingResult& rs = scored.rs;
          budget.Count();
          result.stats.quality_evaluations = budget.evaluations();
          if (!rs.force_closure) {
            score = rs.J_normalized - 2.0;
          } else {
            any_force_closure = true;
            if (!scored.closed) {
              kinematics::IkResult ik;
              scored.closed = RealizeGrasp(hand, preform, theta, contacts, realize, &data, &ik);
              result.stats.solver_iterations += ik.iterations;
            }
            PlannedGrasp g = std::move(*scored.closed);
            g.quality.force_closure = rs.force_closure;
            g.quality.J = rs.J;
            g.quality.J_normalized = rs.J_normalized;
            g.quality.s = rs.s;
            g.quality.d = rs.d;
            const AcceptanceReport report =
                CheckAcceptance(object, hand, self, g, search_acceptance, &data);
            StoreAcceptanceMeasures(report, &g);
            if (report.accepted) {
              score = rs.J_normalized;
              if (request.on_progress && (set.size() == 0 || rs.J_normalized > best_accepted_jn)) {
                request.on_progress(PlanProgress{budget.ElapsedMs(), budget.evaluations(), rs.J});
              }
              best_accepted_jn = std::max(best_accepted_jn, rs.J_normalized);
              set.Offer(std::move(g));
              if (rs.J >= options.j_threshold) break;  // this chain is done
            } else {
              score = rs.J_normalized - 1.0;
              last_acceptance_failure = report.reason;
              closest.Offer(preform.type(), report, search_acceptance, hand, g.q);
            }
          }
        }
        if (score > best_score) {
          best_score = score;
          best_theta = theta;
        }
      }
    }
  }

  // The reported quality (the full evaluation, with epsilon and volume, of the final contacts)
  // and exact acceptance measures: the loop's check bounds penetrations within the limit only.
  result.grasps = FinalizeGrasps(set.Take(), object, hand, self, request.quality,
                                 request.acceptance, &data, &last_acceptance_failure);
  if (!result.grasps.empty()) {
    const PlannedGrasp& best = result.grasps.front();
    result.status = PlanStatus::kSuccess;
    result.message =
        internal::AcceptedMessage(best.type, best.quality.J, result.stats.quality_evaluations,
                                  static_cast<int>(result.grasps.size()));
    result.grasp = best;
  } else if (time_out) {
    result.status = PlanStatus::kTimeLimit;
    result.message =
        Format("time limit of %.0f ms reached before a grasp was accepted", budget.time_limit_ms());
  } else if (any_force_closure) {
    result.status = PlanStatus::kUnreachable;
    result.message = closest.empty() ? internal::UnreachableMessage(last_acceptance_failure)
                                     : internal::UnreachableMessage(closest);
  } else {
    result.status = PlanStatus::kNoForceClosure;
    result.message = internal::NoForceClosureMessage(any_contacts, last_ray_failure);
  }
  result.stats.time_ms = budget.ElapsedMs();
  return result;
}

}  // namespace trigrasp::planning
