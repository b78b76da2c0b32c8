#pragma once
/// @file
/// Reference implementation of contract §3 with Qhull (reentrant C++ API): convex hull of W,
/// ray-facet intersection, Ferrari-Canny epsilon and hull volume. Independent of the LP path.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "quality/contact.h"

namespace trigrasp::quality {

/// Outcome of a Qhull hull computation.
enum class HullStatus {
  kOk,             ///< hull computed.
  kRankDeficient,  ///< affine rank < 6: no 6-D hull, not force closure, s = 0, volume = 0.
  kQhullError,     ///< Qhull raised an error; `message` holds Qhull's text.
};

/// Result of QhullRayShoot().
struct HullQuality {
  HullStatus status = HullStatus::kRankDeficient;
  std::string message;         ///< Qhull's error message when status == kQhullError.
  bool force_closure = false;  ///< s > d.
  double s = 0.0, d = 0.0;
  double J = -1.0, J_normalized = -1.0;
  double epsilon =
      0.0;  ///< distance from O to the nearest facet when O is strictly inside, else 0.
  double volume = 0.0;
  int facets = 0;
  /// When asked for and epsilon > 0: the columns of `wrenches` on the facet nearest O, ascending
  /// (the vertices of every triangulated piece of that facet: a piece alone may be a flat
  /// simplex); else empty.
  std::vector<int> nearest_facet;
};

/// Hull-based evaluation of the wrench points (columns of `wrenches`, 6 x N).
/// Never throws for degenerate input: Qhull errors become kQhullError. About 0.6 ms for N = 24.
/// `nearest_facet` also gathers HullQuality::nearest_facet (one more pass over the facets).
HullQuality QhullRayShoot(
    const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches,
    bool nearest_facet = false);

/// Convenience: wrenches of the contacts (as given, not validated), then QhullRayShoot().
HullQuality QhullRayShoot(const std::vector<Contact>& contacts, const QualityOptions& options,
                          const WrenchFrame& frame);

}  // namespace trigrasp::quality
