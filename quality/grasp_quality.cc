#include "quality/grasp_quality.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "quality/grasp_wrench_space.h"
#include "quality/qhull_reference.h"
#include "quality/ray_shooting.h"

namespace trigrasp::quality {

namespace {
std::string Num(double x) {
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}
}  // namespace

double DefaultTorqueScale(const std::vector<Contact>& contacts, const Eigen::Vector3d& center) {
  double rho = 0.0;
  for (const Contact& c : contacts) rho = std::max(rho, (c.p_OC - center).norm());
  return rho;
}

std::vector<Contact> ValidateContacts(const std::vector<Contact>& contacts,
                                      const QualityOptions& options, const WrenchFrame& frame) {
  if (contacts.size() < 2) {
    throw std::invalid_argument("contacts: " + std::to_string(contacts.size()) +
                                " given, at least 2 are needed");
  }
  if (contacts.size() > static_cast<size_t>(kMaxContacts)) {
    throw std::invalid_argument("contacts: " + std::to_string(contacts.size()) +
                                " given, at most " + std::to_string(kMaxContacts) +
                                " are supported");
  }
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (!frame.center.allFinite()) throw std::invalid_argument("center: not finite");
  if (!std::isfinite(frame.torque_scale) || frame.torque_scale <= 0.0) {
    throw std::invalid_argument("torque_scale: " + Num(frame.torque_scale) +
                                " is not a finite number > 0");
  }
  std::vector<Contact> out = contacts;
  for (size_t i = 0; i < out.size(); ++i) {
    const std::string field = "contacts[" + std::to_string(i) + "]";
    if (!out[i].p_OC.allFinite()) throw std::invalid_argument(field + ".point: not finite");
    const double len = out[i].nhat_OC.norm();
    if (!std::isfinite(len)) throw std::invalid_argument(field + ".normal: not finite");
    if (std::abs(len - 1.0) > 1e-6) {
      throw std::invalid_argument(field + ".normal: length " + Num(len) + " is not 1");
    }
    out[i].nhat_OC /= len;
  }
  // Coincident contacts: closer than 1e-9 rho (relative, so it holds at every object scale).
  for (size_t i = 0; i < out.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if ((out[i].p_OC - out[j].p_OC).norm() <= 1e-9 * frame.torque_scale) {
        throw std::invalid_argument("contacts[" + std::to_string(i) +
                                    "].point: coincides with contacts[" + std::to_string(j) +
                                    "].point");
      }
    }
  }
  return out;
}

GraspQuality EvaluateGraspQuality(const std::vector<Contact>& contacts,
                                  const QualityOptions& options, const WrenchFrame& frame) {
  return EvaluateGraspQuality(contacts, options, frame, nullptr);
}

GraspQuality EvaluateGraspQuality(const std::vector<Contact>& contacts,
                                  const QualityOptions& options, const WrenchFrame& frame,
                                  std::vector<int>* epsilon_facet) {
  if (epsilon_facet != nullptr) epsilon_facet->clear();
  const std::vector<Contact> valid = ValidateContacts(contacts, options, frame);
  const int n = static_cast<int>(valid.size());
  const long wrenches = static_cast<long>(n) * WrenchesPerContact(options);
  if (wrenches > kMaxHullWrenches) {
    throw std::invalid_argument("cone_edges: " + std::to_string(options.cone_edges) + " with " +
                                std::to_string(n) + " contacts gives " + std::to_string(wrenches) +
                                " wrenches; the hull for epsilon and volume supports at most " +
                                std::to_string(kMaxHullWrenches));
  }
  RayShootingWorkspace workspace(std::max(n, 2), std::max(options.cone_edges, 3));
  const RayShootingResult ray = RayShoot(valid.data(), n, options, frame, &workspace);
  GraspQuality q;
  q.force_closure = ray.force_closure;
  q.J = ray.J;
  q.J_normalized = ray.J_normalized;
  q.s = ray.s;
  q.d = ray.d;
  if (ray.affine_rank == 6) {
    const HullQuality hull = QhullRayShoot(workspace.wrenches(), epsilon_facet != nullptr);
    if (hull.status == HullStatus::kQhullError) {
      // Only numerically degenerate wrench sets get here (e.g. one contact 4,000 km from the
      // others: found by fuzz_quality_json): bad input, reported as such with Qhull's message.
      throw std::invalid_argument(
          "contacts: the grasp wrench space is numerically degenerate (Qhull: " + hull.message +
          ")");
    }
    if (hull.status == HullStatus::kOk) {
      q.volume = hull.volume;
      // epsilon follows the fast path's verdict; Qhull's facet distance when force closure.
      if (q.force_closure) {
        double nearest = hull.epsilon;
        if (!hull.force_closure) nearest = 0.0;  // within round-off of the boundary
        q.epsilon = nearest;
        if (epsilon_facet != nullptr && q.epsilon > 0.0) *epsilon_facet = hull.nearest_facet;
      }
    }
  }
  // Extreme friction or torque scales can overflow the hull's volume (a product of six
  // coordinates) or the ray's length: no measure may come back infinite or NaN (found by
  // fuzz_quality_json with friction 3.3e56).
  if (!std::isfinite(q.s) || !std::isfinite(q.d) || !std::isfinite(q.epsilon) ||
      !std::isfinite(q.volume)) {
    throw std::invalid_argument(
        "friction, torque_scale: the grasp wrench space overflows double precision (friction " +
        Num(options.friction) + ", torque_scale " + Num(frame.torque_scale) + ")");
  }
  return q;
}

}  // namespace trigrasp::quality
