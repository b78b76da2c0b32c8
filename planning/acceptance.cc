#include "planning/acceptance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_collision.h"
#include "math/planes.h"
#include "planning/internal/plan_messages.h"
#include "quality/grasp_quality.h"
#include "quality/grasp_wrench_space.h"

namespace trigrasp::planning {
namespace {

using internal::Mm;

// Signed distance of p_O to the hull of the link carrying `pad` where the nearest hull feature is
// a facet (the largest facet-plane distance; a lower bound of it near edges and corners).
double HullPlaneDistance(const kinematics::HandModel& hand, const kinematics::HandData& data,
                         const Eigen::Isometry3d& X_OH, kinematics::PadId pad,
                         const Eigen::Vector3d& p_O) {
  const int link = hand.pad(pad).link;
  const Eigen::Vector3d p_L = (X_OH * data.X_HL[link]).inverse() * p_O;
  return math::MaxPlaneValue(hand.link(link).hull.planes, p_L);
}

}  // namespace

bool AcceptanceOptions::IsValid(std::string* error) const {
  auto check = [&](double v, const char* name) {
    if (!(v >= 0 && std::isfinite(v))) {
      if (error) *error = std::string(name) + " must be finite and >= 0";
      return false;
    }
    return true;
  };
  if (!check(max_reach_error_m, "max_reach_error_m") ||
      !check(max_surface_distance_m, "max_surface_distance_m") ||
      !check(max_penetration_m, "max_penetration_m") ||
      !check(max_table_penetration_m, "max_table_penetration_m") ||
      !check(joint_limit_tolerance, "joint_limit_tolerance")) {
    return false;
  }
  if (!std::isfinite(z_table)) {
    if (error) *error = "z_table must be finite";
    return false;
  }
  return true;
}

Eigen::Vector3d LinkTouchPoint(const kinematics::HandModel& hand, const kinematics::HandData& data,
                               const Eigen::Isometry3d& X_OH, kinematics::PadId pad,
                               const Eigen::Vector3d& p_O, const Eigen::Vector3d& n_O) {
  const kinematics::Pad& pd = hand.pad(pad);
  const Eigen::Isometry3d X_OL = X_OH * data.X_HL[pd.link];
  const Eigen::Vector3d pad_O = X_OL * pd.p_LP;
  const Eigen::Matrix3Xd& v = hand.link(pd.link).hull.vertices;
  double deepest = n_O.dot(pad_O);
  for (int i = 0; i < v.cols(); ++i) deepest = std::max(deepest, n_O.dot(X_OL * v.col(i)));
  Eigen::Vector3d best = pad_O;
  double best_d = n_O.dot(pad_O) >= deepest - kTouchBand ? (pad_O - p_O).norm()
                                                         : std::numeric_limits<double>::infinity();
  for (int i = 0; i < v.cols(); ++i) {
    const Eigen::Vector3d x = X_OL * v.col(i);
    if (n_O.dot(x) < deepest - kTouchBand) continue;
    const double d = (x - p_O).norm();
    if (d < best_d) {
      best_d = d;
      best = x;
    }
  }
  return best;
}

bool TooSmallForAcceptance(const meshes::ObjectModel& object, const AcceptanceOptions& options,
                           std::string* why) {
  const double extent = object.bounds().sizes().maxCoeff();
  const double floor =
      kMinObjectSizeInTolerances * std::max(options.max_reach_error_m, options.max_penetration_m);
  if (extent >= floor) return false;
  if (why != nullptr) {
    std::ostringstream s;
    s << "the object is " << extent * 1e3 << " mm across, below " << kMinObjectSizeInTolerances
      << " x the acceptance tolerance (" << floor * 1e3
      << " mm): fingertips anywhere on it would pass the checks";
    *why = s.str();
  }
  return true;
}

kinematics::SelfCollisionChecker MakeAcceptanceSelfChecker(const kinematics::HandModel& hand) {
  return kinematics::SelfCollisionChecker(hand, /*include_palm=*/true);
}

AcceptanceReport CheckAcceptance(const meshes::ObjectModel& object,
                                 const kinematics::HandModel& hand,
                                 const kinematics::SelfCollisionChecker& self,
                                 const PlannedGrasp& grasp, const AcceptanceOptions& options,
                                 kinematics::HandData* scratch) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("acceptance options: " + error);
  if (grasp.q.size() != hand.num_dofs()) {
    throw std::invalid_argument("grasp q: size " + std::to_string(grasp.q.size()) + ", hand has " +
                                std::to_string(hand.num_dofs()) + " dofs");
  }
  AcceptanceReport r;
  r.force_closure = grasp.quality.force_closure && grasp.quality.J > 0;

  kinematics::ForwardKinematics(hand, grasp.q, scratch, kinematics::FkLevel::kPoses);
  // Reach: where each contact's pad link touches it, against the contact point.
  r.max_reach_error_m = 0;
  r.max_surface_distance_m = 0;
  for (const GraspContact& c : grasp.contacts) {
    const double reach =
        c.planned
            ? (LinkTouchPoint(hand, *scratch, grasp.X_OH, c.pad, c.p_OC, c.nhat_OC) - c.p_OC).norm()
            : std::abs(HullPlaneDistance(hand, *scratch, grasp.X_OH, c.pad, c.p_OC));
    r.max_reach_error_m = std::max(r.max_reach_error_m, reach);
    r.max_surface_distance_m =
        std::max(r.max_surface_distance_m, std::abs(object.SignedDistance(c.p_OC).distance));
  }
  r.reach_ok = r.max_reach_error_m <= options.max_reach_error_m;
  r.surface_ok = r.max_surface_distance_m <= options.max_surface_distance_m;
  r.limits_ok = hand.WithinLimits(grasp.q, options.joint_limit_tolerance);
  const bool stop = options.stop_at_first_failure &&
                    !(r.force_closure && r.limits_ok && r.reach_ok && r.surface_ok);

  std::vector<kinematics::LinkDistance> distances;
  distances.reserve(hand.num_links());
  // Finger against finger and against the palm: a few hull pairs, cheaper than the object.
  double min_self = std::numeric_limits<double>::infinity();
  int self_a = -1, self_b = -1;
  if (!stop) {
    self.Distances(*scratch, &distances);
    for (const kinematics::LinkDistance& d : distances) {
      if (d.distance < min_self) {
        min_self = d.distance;
        self_a = d.link;
        self_b = d.other_link;
      }
    }
  }
  r.max_self_penetration_m = std::isfinite(min_self) ? std::max(0.0, -min_self) : 0.0;
  r.self_collision_ok = r.max_self_penetration_m <= options.max_penetration_m;
  const bool stop_self = stop || (options.stop_at_first_failure && !r.self_collision_ok);

  kinematics::HandObjectOptions hoo;
  // Only penetration matters here: links and sample groups whose Lipschitz lower bound is
  // positive cannot penetrate, so a zero cutoff skips them and the result stays exact; with
  // -max_penetration_m only what can exceed the limit is sampled.
  hoo.cutoff_m = options.exact_penetration ? 0.0 : -options.max_penetration_m;
  // Samples outside the object cannot penetrate: exact values are needed only as deep as the
  // limit (deeper ones fail it, and may be overstated by the search tolerance).
  hoo.exact_band_m = options.max_penetration_m;
  double min_distance = std::numeric_limits<double>::infinity();
  if (!stop_self) {
    kinematics::HandObjectDistances(hand, *scratch, grasp.X_OH, object, hoo, &distances);
    for (const kinematics::LinkDistance& d : distances) {
      min_distance = std::min(min_distance, d.distance);
    }
  }
  r.max_penetration_m = std::isfinite(min_distance) ? std::max(0.0, -min_distance) : 0.0;
  r.penetration_ok = r.max_penetration_m <= options.max_penetration_m;

  r.table_ok = true;
  r.min_table_clearance_m = std::numeric_limits<double>::infinity();
  if (options.table && !(stop_self || (options.stop_at_first_failure && !r.penetration_ok))) {
    kinematics::HandTableDistances(hand, *scratch, grasp.X_OH, options.z_table, &distances);
    for (const kinematics::LinkDistance& d : distances) {
      r.min_table_clearance_m = std::min(r.min_table_clearance_m, d.distance);
    }
    r.table_ok = r.min_table_clearance_m >= -options.max_table_penetration_m;
  }

  r.accepted = r.force_closure && r.reach_ok && r.surface_ok && r.self_collision_ok &&
               r.penetration_ok && r.table_ok && r.limits_ok;
  if (!r.force_closure) {
    r.reason = "the contacts are not force closure";
  } else if (!r.limits_ok) {
    r.reason = "the joints are outside their limits";
  } else if (!r.reach_ok) {
    r.reason = "a pad is " + Mm(r.max_reach_error_m) + " from its contact (limit " +
               Mm(options.max_reach_error_m) + ")";
  } else if (!r.surface_ok) {
    r.reason = "a contact is " + Mm(r.max_surface_distance_m) + " from the surface (limit " +
               Mm(options.max_surface_distance_m) + ")";
  } else if (!r.self_collision_ok) {
    r.reason = "links " + hand.link(self_a).name + " and " + hand.link(self_b).name +
               " overlap by " + Mm(r.max_self_penetration_m) + " (limit " +
               Mm(options.max_penetration_m) + ")";
  } else if (!r.penetration_ok) {
    r.reason = "a link penetrates the object by " + Mm(r.max_penetration_m) + " (limit " +
               Mm(options.max_penetration_m) + ")";
  } else if (!r.table_ok) {
    r.reason = "a link is " + Mm(-r.min_table_clearance_m) + " below the table";
  }
  return r;
}

void AddTouchingContacts(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                         const AcceptanceOptions& options, PlannedGrasp* grasp,
                         kinematics::HandData* scratch) {
  kinematics::ForwardKinematics(hand, grasp->q, scratch, kinematics::FkLevel::kPoses);
  kinematics::HandObjectOptions hoo;
  hoo.cutoff_m = options.max_surface_distance_m;  // farther links are bounded, not refined
  std::vector<kinematics::LinkDistance> distances;
  kinematics::HandObjectDistances(hand, *scratch, grasp->X_OH, object, hoo, &distances);
  for (const kinematics::LinkDistance& d : distances) {
    if (!(d.distance <= options.max_surface_distance_m)) continue;
    const bool held =
        std::any_of(grasp->contacts.begin(), grasp->contacts.end(),
                    [&](const GraspContact& c) { return hand.pad(c.pad).link == d.link; });
    if (held) continue;
    int pad = -1;
    for (int p = 0; p < kinematics::kNumPads && pad < 0; ++p) {
      if (hand.pad(static_cast<kinematics::PadId>(p)).link == d.link) pad = p;
    }
    if (pad < 0) continue;
    const meshes::SignedDistanceResult s = object.SignedDistance(d.p_other);
    // A zero gradient (the point on a zero-area triangle, whose pseudo-normal and face normal
    // both vanish) has no inward direction: such a point carries no contact.
    if (!(s.gradient.squaredNorm() > 0)) continue;
    GraspContact c;
    c.pad = static_cast<kinematics::PadId>(pad);
    c.finger = std::string(hand.PadFingerName(c.pad));
    c.link = hand.pad(c.pad).link_name;
    c.p_OC = d.p_other;
    c.nhat_OC = -s.gradient.normalized();
    c.planned = false;
    grasp->contacts.push_back(std::move(c));
  }
}

void StoreAcceptanceMeasures(const AcceptanceReport& report, PlannedGrasp* grasp) {
  grasp->max_reach_error_m = report.max_reach_error_m;
  grasp->max_penetration_m = report.max_penetration_m;
  grasp->max_self_penetration_m = report.max_self_penetration_m;
}

std::vector<quality::Contact> QualityContacts(const PlannedGrasp& grasp) {
  std::vector<quality::Contact> out;
  out.reserve(grasp.contacts.size());
  for (const GraspContact& c : grasp.contacts) out.push_back({c.p_OC, c.nhat_OC});
  return out;
}

namespace {

quality::WrenchFrame ObjectFrame(const meshes::ObjectModel& object) {
  quality::WrenchFrame frame;
  frame.center = object.center();
  frame.torque_scale = object.torque_scale();
  return frame;
}

}  // namespace

quality::GraspQuality ReportedQuality(const meshes::ObjectModel& object, const PlannedGrasp& grasp,
                                      const quality::QualityOptions& options,
                                      std::vector<int>* epsilon_facet) {
  return quality::EvaluateGraspQuality(QualityContacts(grasp), options, ObjectFrame(object),
                                       epsilon_facet);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> ReportedWrenchPoints(
    const meshes::ObjectModel& object, const std::vector<quality::Contact>& contacts,
    const quality::QualityOptions& options) {
  const quality::WrenchFrame frame = ObjectFrame(object);
  return quality::GraspWrenchPoints(quality::ValidateContacts(contacts, options, frame), options,
                                    frame);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> ReportedWrenchPoints(
    const meshes::ObjectModel& object, const PlannedGrasp& grasp,
    const quality::QualityOptions& options) {
  return ReportedWrenchPoints(object, QualityContacts(grasp), options);
}

}  // namespace trigrasp::planning
