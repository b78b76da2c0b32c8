// Qhull reference path. Kept C++17: Qhull's C++ headers do not compile as C++20 with GCC 12.
#include "quality/qhull_reference.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacet.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullHyperplane.h>
#include <libqhullcpp/QhullVertex.h>
#include <libqhullcpp/QhullVertexSet.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

#include "quality/grasp_wrench_space.h"

namespace trigrasp::quality {

namespace {
constexpr double kZeroDistance = 1e-12;  // contract §3
}  // namespace

HullQuality QhullRayShoot(
    const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches,
    bool nearest_facet) {
  HullQuality out;
  const Eigen::Matrix<double, 6, Eigen::Dynamic> w = wrenches;  // contiguous, column-major
  const int n = static_cast<int>(w.cols());
  const Eigen::Matrix<double, 6, 1> p =
      n > 0 ? Eigen::Matrix<double, 6, 1>(w.rowwise().mean()) : Eigen::Matrix<double, 6, 1>::Zero();
  out.d = p.norm();
  // Affine rank by a full SVD (independent of the fast path's QR + 6x6 SVD).
  if (n < 7 || AffineRank(w) < 6) {
    out.status = HullStatus::kRankDeficient;
    return out;
  }
  // One Qhull object per call (reentrant); messages go to local streams, never to stderr.
  std::ostringstream qhull_out, qhull_err;
  try {
    orgQhull::Qhull qhull;
    qhull.setOutputStream(&qhull_out);
    qhull.setErrorStream(&qhull_err);
    // Qt: triangulated output (simplicial facets in 6-D).
    qhull.runQhull("", 6, n, w.data(), "Qt");
    const Eigen::Matrix<double, 6, 1> u =
        out.d > 0.0 ? Eigen::Matrix<double, 6, 1>(-p / out.d)
                    : Eigen::Matrix<double, 6, 1>(Eigen::Matrix<double, 6, 1>::Unit(0));
    double s = std::numeric_limits<double>::infinity();
    double nearest = std::numeric_limits<double>::infinity();
    Eigen::Matrix<double, 6, 1> nearest_normal = Eigen::Matrix<double, 6, 1>::Zero();
    int facets = 0;
    for (const orgQhull::QhullFacet& facet : qhull.facetList()) {
      const orgQhull::QhullHyperplane plane = facet.hyperplane();
      // Qhull: unit normal nf, offset o, inside points satisfy nf.x + o <= 0.
      const Eigen::Map<const Eigen::Matrix<double, 6, 1>> nf(plane.coordinates());
      const double offset = plane.offset();
      ++facets;
      if (-offset < nearest) {  // signed distance from O to the facet plane
        nearest = -offset;
        nearest_normal = nf;
      }
      const double along = nf.dot(u);
      if (along > 0.0) {
        // P + tau u reaches the plane at tau = -(nf.P + o) / (nf.u).
        s = std::min(s, -(nf.dot(p) + offset) / along);
      }
    }
    out.facets = facets;
    out.s = s;
    out.volume = qhull.volume();
    out.force_closure = out.s > out.d;
    out.epsilon = out.force_closure ? std::max(0.0, nearest) : 0.0;
    if (nearest_facet && out.epsilon > 0.0) {
      // 'Qt' splits a merged facet into simplices, some of them flat: gather the vertices of
      // every piece on the nearest hyperplane, which together span it.
      constexpr double kSamePlane = 1e-12;
      for (const orgQhull::QhullFacet& facet : qhull.facetList()) {
        const orgQhull::QhullHyperplane plane = facet.hyperplane();
        const Eigen::Map<const Eigen::Matrix<double, 6, 1>> nf(plane.coordinates());
        if (std::abs(-plane.offset() - nearest) > kSamePlane ||
            (nf - nearest_normal).norm() > kSamePlane) {
          continue;
        }
        for (const orgQhull::QhullVertex& v : facet.vertices()) {
          out.nearest_facet.push_back(static_cast<int>(v.point().id()));
        }
      }
      std::sort(out.nearest_facet.begin(), out.nearest_facet.end());
      out.nearest_facet.erase(std::unique(out.nearest_facet.begin(), out.nearest_facet.end()),
                              out.nearest_facet.end());
    }
    if (out.d <= kZeroDistance) {
      out.J = std::numeric_limits<double>::infinity();
      out.J_normalized = 1.0;
    } else {
      out.J = (out.s - out.d) / out.d;
      out.J_normalized = (out.s - out.d) / std::max(out.s, out.d);
    }
    out.status = HullStatus::kOk;
  } catch (const std::exception& e) {
    HullQuality failed;
    failed.status = HullStatus::kQhullError;
    failed.d = out.d;
    failed.message = e.what();
    // Keep it one line.
    for (char& c : failed.message) {
      if (c == '\n') c = ' ';
    }
    return failed;
  }
  return out;
}

HullQuality QhullRayShoot(const std::vector<Contact>& contacts, const QualityOptions& options,
                          const WrenchFrame& frame) {
  return QhullRayShoot(GraspWrenchPoints(contacts, options, frame));
}

}  // namespace trigrasp::quality
