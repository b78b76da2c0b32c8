#include "meshes/convex_hull.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullFacet.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullVertex.h>
#include <libqhullcpp/QhullVertexSet.h>

#include <stdexcept>
#include <utility>
#include <vector>

namespace trigrasp::meshes {

ConvexHull ComputeConvexHull(const Eigen::Matrix3Xd& points, const std::string& what) {
  if (points.cols() < 4) {
    throw std::invalid_argument(what + ": convex hull needs at least 4 points, got " +
                                std::to_string(points.cols()));
  }
  orgQhull::Qhull qhull;
  try {
    qhull.runQhull("", 3, static_cast<int>(points.cols()), points.data(), "Qt");
  } catch (const std::exception& e) {
    // Qhull's message runs over dozens of lines (options, round-off, advice): keep its first.
    const std::string message = e.what();
    throw std::invalid_argument(what + ": convex hull failed (flat or degenerate points?): " +
                                message.substr(0, message.find('\n')));
  }
  std::vector<int> remap(points.cols(), -1);
  std::vector<int> kept;  // input index of each hull vertex
  std::vector<Eigen::Vector3i> tris;
  std::vector<Eigen::Vector4d> planes;
  for (const orgQhull::QhullFacet& f : qhull.facetList()) {
    if (!f.isGood()) continue;
    const orgQhull::QhullVertexSet vs = f.vertices();
    if (vs.size() != 3) continue;
    Eigen::Vector3i tri;
    int k = 0;
    for (const orgQhull::QhullVertex& v : vs) {
      const int id = v.point().id();
      if (remap[id] < 0) {
        remap[id] = static_cast<int>(kept.size());
        kept.push_back(id);
      }
      tri[k++] = remap[id];
    }
    const double* h = f.hyperplane().coordinates();
    const Eigen::Vector3d normal(h[0], h[1], h[2]);
    const Eigen::Vector3d a = points.col(kept[tri[0]]);
    const Eigen::Vector3d n = (Eigen::Vector3d(points.col(kept[tri[1]])) - a)
                                  .cross(Eigen::Vector3d(points.col(kept[tri[2]])) - a);
    if (n.dot(normal) < 0) std::swap(tri[1], tri[2]);
    tris.push_back(tri);
    planes.emplace_back(h[0], h[1], h[2], f.hyperplane().offset());
  }
  if (tris.size() < 4) throw std::invalid_argument(what + ": convex hull has no volume");
  ConvexHull hull;
  hull.mesh.vertices.resize(3, static_cast<Eigen::Index>(kept.size()));
  for (size_t i = 0; i < kept.size(); ++i) hull.mesh.vertices.col(i) = points.col(kept[i]);
  hull.mesh.triangles.resize(3, static_cast<Eigen::Index>(tris.size()));
  hull.planes.resize(4, static_cast<Eigen::Index>(planes.size()));
  for (size_t i = 0; i < tris.size(); ++i) {
    hull.mesh.triangles.col(i) = tris[i];
    hull.planes.col(i) = planes[i];
  }
  return hull;
}

}  // namespace trigrasp::meshes
