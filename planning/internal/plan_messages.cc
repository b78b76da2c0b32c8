#include "planning/internal/plan_messages.h"

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

namespace trigrasp::planning::internal {

std::string GraspTypeProse(taxonomy::GraspType type) {
  switch (type) {
    case taxonomy::GraspType::kPinch:
      return "pinch";
    case taxonomy::GraspType::kThumbSupportedPinch:
      return "thumb-supported pinch";
    case taxonomy::GraspType::kSpherical:
      return "spherical";
    case taxonomy::GraspType::kPalmSupportedPinch:
      return "palm-supported pinch";
  }
  return "unknown";
}

std::string PreformFailureSentence(taxonomy::PreformStatus status) {
  switch (status) {
    case taxonomy::PreformStatus::kOk:
      return "every finger ray hit the object";
    case taxonomy::PreformStatus::kRayMissed:
      return "a finger ray missed the object";
    case taxonomy::PreformStatus::kBackFacing:
      return "a finger ray started inside the object";
  }
  return "a finger ray failed";
}

std::string QualityEvaluations(long n) {
  return std::to_string(n) + (n == 1 ? " quality evaluation" : " quality evaluations");
}

std::string AcceptedMessage(taxonomy::GraspType type, double J, long evaluations, int count) {
  char j[64];
  std::snprintf(j, sizeof(j), "%.4g", J);
  const std::string after = ") after " + QualityEvaluations(evaluations);
  if (count > 1) {
    return std::to_string(count) + " grasps accepted (best: " + GraspTypeProse(type) +
           ", J = " + j + after;
  }
  return GraspTypeProse(type) + " grasp accepted (J = " + j + after;
}

std::string Mm(double metres) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3f mm", metres * 1e3);
  return buf;
}

std::string UnreachableMessage(const std::string& last_failure) {
  std::string m =
      "force-closure contacts were found, but no placement of the hand on them passed the "
      "acceptance check";
  if (!last_failure.empty()) m += " (last attempt: " + last_failure + ")";
  return m;
}

std::string ViolationSentence(const AcceptanceReport& report, const AcceptanceOptions& options,
                              const kinematics::HandModel& hand, const Eigen::VectorXd& q,
                              double* worst) {
  std::vector<std::pair<double, std::string>> failed;  // (measured / limit, clause)
  auto ratio = [](double measured, double limit) { return measured / std::max(limit, 1e-12); };
  if (report.max_reach_error_m > options.max_reach_error_m) {
    failed.push_back({ratio(report.max_reach_error_m, options.max_reach_error_m),
                      "a pad is " + Mm(report.max_reach_error_m) + " from its contact (limit " +
                          Mm(options.max_reach_error_m) + ")"});
  }
  if (report.max_surface_distance_m > options.max_surface_distance_m) {
    failed.push_back({ratio(report.max_surface_distance_m, options.max_surface_distance_m),
                      "a contact is " + Mm(report.max_surface_distance_m) +
                          " from the surface (limit " + Mm(options.max_surface_distance_m) + ")"});
  }
  if (report.max_penetration_m > options.max_penetration_m) {
    failed.push_back({ratio(report.max_penetration_m, options.max_penetration_m),
                      "a link penetrates the object by " + Mm(report.max_penetration_m) +
                          " (limit " + Mm(options.max_penetration_m) + ")"});
  }
  if (report.max_self_penetration_m > options.max_penetration_m) {
    failed.push_back({ratio(report.max_self_penetration_m, options.max_penetration_m),
                      "two links of the hand overlap by " + Mm(report.max_self_penetration_m) +
                          " (limit " + Mm(options.max_penetration_m) + ")"});
  }
  if (options.table && report.min_table_clearance_m < -options.max_table_penetration_m) {
    failed.push_back({ratio(-report.min_table_clearance_m, options.max_table_penetration_m),
                      "a link is " + Mm(-report.min_table_clearance_m) +
                          " below the table (limit " + Mm(options.max_table_penetration_m) + ")"});
  }
  if (q.size() == hand.num_dofs()) {
    double excess = 0;
    int dof = -1;
    for (int d = 0; d < hand.num_dofs(); ++d) {
      const double e = std::max(hand.q_lower()[d] - q[d], q[d] - hand.q_upper()[d]);
      if (e > excess) excess = e, dof = d;
    }
    if (dof >= 0 && excess > options.joint_limit_tolerance) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), " is %.4g rad outside its limits", excess);
      failed.push_back(
          {ratio(excess, options.joint_limit_tolerance), "joint " + hand.dof_names()[dof] + buf});
    }
  }
  std::stable_sort(failed.begin(), failed.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  *worst = failed.empty() ? 0.0 : failed.front().first;
  std::string sentence;
  for (size_t i = 0; i < failed.size(); ++i) {
    sentence += (i == 0 ? "" : i + 1 == failed.size() ? " and " : ", ") + failed[i].second;
  }
  return sentence;
}

void ClosestRejection::Offer(taxonomy::GraspType type, const AcceptanceReport& report,
                             const AcceptanceOptions& options, const kinematics::HandModel& hand,
                             const Eigen::VectorXd& q) {
  double worst = 0;
  std::string sentence = ViolationSentence(report, options, hand, q, &worst);
  if (sentence.empty() || !(worst < worst_)) return;
  type_ = type;
  worst_ = worst;
  sentence_ = std::move(sentence);
}

std::string UnreachableMessage(const ClosestRejection& closest) {
  if (closest.empty()) return UnreachableMessage(std::string());
  return UnreachableMessage(std::string()) + "; the closest was a " +
         GraspTypeProse(closest.type()) + " grasp, where " + closest.violations();
}

std::string NoForceClosureMessage(bool any_contacts, const std::string& last_ray_failure) {
  if (any_contacts) return "none of the contact sets found on the object is force closure";
  return "no preform put every finger on the object (" +
         (last_ray_failure.empty() ? std::string("none was tried") : last_ray_failure) + ")";
}

}  // namespace trigrasp::planning::internal
