#pragma once
/// @file
/// Full grasp-quality evaluation (contract §3): ray-shooting J (fast path) plus the Qhull-based
/// Ferrari-Canny epsilon and wrench-space volume, with input validation.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "quality/contact.h"

namespace trigrasp::quality {

/// Most wrench points EvaluateGraspQuality() hands to Qhull. A 6-D hull's cost grows about as
/// N^2.5 (measured here: 24 points 10 ms, 128 points 0.6 s, 256 points 6 s of CPU under load), so
/// larger sets (e.g. cone_edges 410 x 3 contacts, minutes) are refused up front.
inline constexpr int kMaxHullWrenches = 256;

/// Quality of one grasp (contract §3, §5).
struct GraspQuality {
  bool force_closure = false;  ///< s > d.
  double J = -1.0;             ///< (s - d) / d; +inf when d <= 1e-12 (JSON null).
  double J_normalized = -1.0;  ///< (s - d) / max(s, d).
  double s = 0.0;              ///< |PQ|.
  double d = 0.0;              ///< |PO|.
  double epsilon =
      0.0;  ///< Ferrari-Canny L1: distance from O to the nearest facet of W (0 if not FC).
  double volume = 0.0;  ///< 6-D volume of W (0 when W is not full-dimensional).
};

/// Checks a grasp and returns its contacts with normals normalised.
/// @throws std::invalid_argument naming the field: fewer than 2 contacts ("contacts: ..."),
/// non-finite points, zero/NaN normals or normals whose length differs from 1 by more than 1e-6
/// ("contacts[2].normal: length 0.5 is not 1"), coincident contacts (|p_i - p_j| <= 1e-9 rho),
/// bad options (QualityOptions::IsValid), rho <= 0 or non-finite center.
std::vector<Contact> ValidateContacts(const std::vector<Contact>& contacts,
                                      const QualityOptions& options, const WrenchFrame& frame);

/// max_i |p_i - c|, the contract's default torque scale for a contact list (§5).
double DefaultTorqueScale(const std::vector<Contact>& contacts, const Eigen::Vector3d& center);

/// Full evaluation: validates, then s, d, J, J_normalized from the fast LP path and epsilon,
/// volume from a Qhull hull of W. About 1 ms (Qhull dominates); use RayShoot() in inner loops.
/// @throws std::invalid_argument on bad input (see ValidateContacts()), and naming cone_edges
/// when the grasp has more than kMaxHullWrenches wrench points.
/// @throws std::invalid_argument with Qhull's message if Qhull fails on a full-rank wrench set
/// (numerically degenerate contacts, e.g. one contact kilometres from the others).
GraspQuality EvaluateGraspQuality(const std::vector<Contact>& contacts,
                                  const QualityOptions& options, const WrenchFrame& frame);

/// Same, and writes into *epsilon_facet the wrench points on the facet of W nearest O (columns
/// of GraspWrenchPoints of the validated contacts, ascending; empty when epsilon = 0). The same
/// points of a similar grasp bound its epsilon cheaply (EpsilonUpperBound).
GraspQuality EvaluateGraspQuality(const std::vector<Contact>& contacts,
                                  const QualityOptions& options, const WrenchFrame& frame,
                                  std::vector<int>* epsilon_facet);

}  // namespace trigrasp::quality
