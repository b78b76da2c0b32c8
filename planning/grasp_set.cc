#include "planning/grasp_set.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace trigrasp::planning {

bool DiversityOptions::IsValid(std::string* error) const {
  auto bad = [&](const char* what) {
    if (error) *error = std::string(what) + ": must be finite and >= 0";
    return false;
  };
  if (!(std::isfinite(min_position_m) && min_position_m >= 0)) return bad("min_position_m");
  if (!(std::isfinite(min_angle_rad) && min_angle_rad >= 0)) return bad("min_angle_rad");
  return true;
}

bool NearGrasps(const PlannedGrasp& a, const PlannedGrasp& b, const DiversityOptions& rule) {
  if (a.type != b.type) return false;
  if ((a.X_OH.translation() - b.X_OH.translation()).norm() >= rule.min_position_m) return false;
  const Eigen::AngleAxisd relative(a.X_OH.linear().transpose() * b.X_OH.linear());
  return std::abs(relative.angle()) < rule.min_angle_rad;
}

GraspCollector::GraspCollector(int capacity, const DiversityOptions& rule)
    : capacity_(capacity), rule_(rule) {
  std::string error;
  if (capacity < 1) throw std::invalid_argument("num_grasps: must be >= 1");
  if (!rule.IsValid(&error)) throw std::invalid_argument("diversity." + error);
  grasps_.reserve(static_cast<size_t>(capacity));
}

double GraspCollector::worst_J_normalized() const {
  return grasps_.empty() ? std::numeric_limits<double>::infinity()
                         : grasps_.back().quality.J_normalized;
}

GraspCollector::Outcome GraspCollector::Offer(PlannedGrasp grasp) {
  const double score = grasp.quality.J_normalized;
  bool near_any = false, beats_near = true;
  for (const PlannedGrasp& kept : grasps_) {
    if (!NearGrasps(kept, grasp, rule_)) continue;
    near_any = true;
    if (!(score > kept.quality.J_normalized)) beats_near = false;
  }
  Outcome outcome = Outcome::kJoined;
  if (near_any) {
    if (!beats_near) return Outcome::kDropped;
    grasps_.erase(
        std::remove_if(grasps_.begin(), grasps_.end(),
                       [&](const PlannedGrasp& kept) { return NearGrasps(kept, grasp, rule_); }),
        grasps_.end());
    outcome = Outcome::kReplaced;
  } else if (full()) {
    if (!(score > grasps_.back().quality.J_normalized)) return Outcome::kDropped;
    grasps_.pop_back();
    outcome = Outcome::kReplaced;
  }
  // After every kept grasp at least as good (ties keep arrival order).
  const auto at = std::upper_bound(
      grasps_.begin(), grasps_.end(), score,
      [](double s, const PlannedGrasp& kept) { return s > kept.quality.J_normalized; });
  grasps_.insert(at, std::move(grasp));
  return outcome;
}

std::vector<PlannedGrasp> GraspCollector::Take() {
  std::vector<PlannedGrasp> out = std::move(grasps_);
  grasps_.clear();
  return out;
}

std::vector<PlannedGrasp> FinalizeGrasps(std::vector<PlannedGrasp> grasps,
                                         const meshes::ObjectModel& object,
                                         const kinematics::HandModel& hand,
                                         const kinematics::SelfCollisionChecker& self,
                                         const quality::QualityOptions& quality,
                                         const AcceptanceOptions& acceptance,
                                         kinematics::HandData* data, std::string* rejection) {
  AcceptanceOptions exact = acceptance;
  exact.exact_penetration = true;
  std::vector<PlannedGrasp> out;
  out.reserve(grasps.size());
  for (PlannedGrasp& g : grasps) {
    AddTouchingContacts(object, hand, exact, &g, data);
    g.quality = ReportedQuality(object, g, quality);
    const AcceptanceReport report = CheckAcceptance(object, hand, self, g, exact, data);
    StoreAcceptanceMeasures(report, &g);
    if (report.accepted) {
      out.push_back(std::move(g));
    } else if (rejection != nullptr) {
      *rejection = "final check: " + report.reason;
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const PlannedGrasp& a, const PlannedGrasp& b) {
    return a.quality.J_normalized > b.quality.J_normalized;
  });
  return out;
}

}  // namespace trigrasp::planning
