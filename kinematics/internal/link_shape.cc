#include "kinematics/internal/link_shape.h"

#include <vector>

namespace trigrasp::kinematics::internal {
namespace {

std::shared_ptr<const std::vector<fcl::Vector3d>> Vertices(const LinkHull& hull) {
  auto verts = std::make_shared<std::vector<fcl::Vector3d>>();
  verts->reserve(hull.vertices.cols());
  for (int v = 0; v < hull.vertices.cols(); ++v) verts->push_back(hull.vertices.col(v));
  return verts;
}

// FCL's face list: per face its vertex count, then its vertex indices.
std::shared_ptr<const std::vector<int>> Faces(const LinkHull& hull) {
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * hull.triangles.cols());
  for (int t = 0; t < hull.triangles.cols(); ++t) {
    faces->push_back(3);
    for (int k = 0; k < 3; ++k) faces->push_back(hull.triangles(k, t));
  }
  return faces;
}

}  // namespace

LinkShape::LinkShape(const LinkHull& hull)
    : convex(Vertices(hull), static_cast<int>(hull.triangles.cols()), Faces(hull)) {}

std::shared_ptr<const LinkShape> MakeLinkShape(const LinkHull& hull) {
  return std::make_shared<const LinkShape>(hull);
}

}  // namespace trigrasp::kinematics::internal
