#include "meshes/collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "meshes/internal/geometry.h"

namespace trigrasp::meshes {
namespace {

std::shared_ptr<fcl::Convexd> MakeFclConvex(const TriangleMesh& hull) {
  auto verts = std::make_shared<std::vector<Eigen::Vector3d>>();
  for (int i = 0; i < hull.num_vertices(); ++i) verts->push_back(hull.vertices.col(i));
  auto faces = std::make_shared<std::vector<int>>();
  for (int t = 0; t < hull.num_triangles(); ++t) {
    faces->push_back(3);
    for (int k = 0; k < 3; ++k) faces->push_back(hull.triangles(k, t));
  }
  return std::make_shared<fcl::Convexd>(verts, hull.num_triangles(), faces);
}

}  // namespace

struct ConvexShape::Impl {
  TriangleMesh hull;
  std::shared_ptr<fcl::Convexd> convex;
};

ConvexShape ConvexShape::FromPoints(const Eigen::Matrix3Xd& points_S) {
  if (!points_S.allFinite()) {
    throw std::invalid_argument("ConvexShape: points contain NaN or infinite coordinates");
  }
  auto impl = std::make_shared<Impl>();
  impl->hull = internal::ConvexHull(points_S, "ConvexShape");
  impl->convex = MakeFclConvex(impl->hull);
  ConvexShape shape;
  shape.impl_ = std::move(impl);
  return shape;
}

const Eigen::Matrix3Xd& ConvexShape::vertices() const { return impl_->hull.vertices; }
const TriangleMesh& ConvexShape::mesh() const { return impl_->hull; }

struct ObjectCollisionModel::Impl {
  ObjectModel object;
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d X_OG = fcl::Transform3d::Identity();  // pose of the FCL geometry in O
};

ObjectCollisionModel::ObjectCollisionModel(const ObjectModel& object) {
  auto impl = std::make_shared<Impl>(Impl{object, nullptr, fcl::Transform3d::Identity()});
  const auto& analytic = object.analytic();
  if (analytic && std::holds_alternative<Box>(analytic->shape)) {
    impl->geometry = std::make_shared<fcl::Boxd>(std::get<Box>(analytic->shape).size);
    impl->X_OG = analytic->X_OP;
  } else if (analytic && std::holds_alternative<Sphere>(analytic->shape)) {
    impl->geometry = std::make_shared<fcl::Sphered>(std::get<Sphere>(analytic->shape).radius);
    impl->X_OG = analytic->X_OP;
  } else if (analytic && std::holds_alternative<Cylinder>(analytic->shape)) {
    const auto& c = std::get<Cylinder>(analytic->shape);
    impl->geometry = std::make_shared<fcl::Cylinderd>(c.radius, c.height);
    impl->X_OG = analytic->X_OP;
  } else if (analytic) {  // cone / frustum: its (convex) tessellation
    impl->geometry = MakeFclConvex(object.mesh());
  } else {
    const TriangleMesh& m = object.mesh();
    auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<Eigen::Vector3d> pts(m.num_vertices());
    for (int i = 0; i < m.num_vertices(); ++i) pts[i] = m.vertices.col(i);
    std::vector<fcl::Triangle> tris(m.num_triangles());
    for (int t = 0; t < m.num_triangles(); ++t) {
      tris[t] = fcl::Triangle(m.triangles(0, t), m.triangles(1, t), m.triangles(2, t));
    }
    bvh->beginModel(m.num_triangles(), m.num_vertices());
    bvh->addSubModel(pts, tris);
    bvh->endModel();
    bvh->computeLocalAABB();
    impl->geometry = bvh;
  }
  impl->geometry->computeLocalAABB();
  impl_ = std::move(impl);
}

const ObjectModel& ObjectCollisionModel::object() const { return impl_->object; }

namespace {

// Is p (frame S) inside the convex hull (outward facet planes)?
bool InsideHull(const TriangleMesh& hull, const Eigen::Vector3d& p) {
  for (int t = 0; t < hull.num_triangles(); ++t) {
    const Eigen::Vector3d a = hull.vertices.col(hull.triangles(0, t));
    const Eigen::Vector3d n =
        (Eigen::Vector3d(hull.vertices.col(hull.triangles(1, t))) - a)
            .cross(Eigen::Vector3d(hull.vertices.col(hull.triangles(2, t))) - a);
    if (n.dot(p - a) > 0) return false;
  }
  return true;
}

}  // namespace

bool ObjectCollisionModel::Collide(const ConvexShape& shape, const Eigen::Isometry3d& X_OA) const {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  const fcl::Transform3d tf_a(X_OA.matrix());
  fcl::collide(shape.impl_->convex.get(), tf_a, impl_->geometry.get(), impl_->X_OG, request,
               result);
  if (result.isCollision()) return true;
  // FCL meshes are surfaces: also catch one body wholly inside the other (no surface crossing).
  const ObjectModel& object = impl_->object;
  if (object.solid() &&
      object.SignedDistance(X_OA * Eigen::Vector3d(shape.vertices().col(0))).distance < 0) {
    return true;
  }
  const Eigen::Vector3d p_O = object.mesh().vertices.col(object.mesh().triangles(0, 0));
  return InsideHull(shape.mesh(), X_OA.inverse() * p_O);
}

DistanceResult ObjectCollisionModel::Distance(const ConvexShape& shape,
                                              const Eigen::Isometry3d& X_OA,
                                              const DistanceRequest& request) const {
  DistanceResult out;
  const fcl::Transform3d tf_a(X_OA.matrix());
  out.collision = Collide(shape, X_OA);
  if (!out.collision) {
    fcl::DistanceRequestd req(true);
    fcl::DistanceResultd res;
    fcl::distance(shape.impl_->convex.get(), tf_a, impl_->geometry.get(), impl_->X_OG, req, res);
    out.distance = res.min_distance;
    // FCL 0.7 may return the two witnesses in swapped order for shape-vs-mesh pairs: the one on
    // the object is the one on its surface.
    Eigen::Vector3d p0 = res.nearest_points[0], p1 = res.nearest_points[1];
    if (std::abs(impl_->object.SignedDistance(p0).distance) <
        std::abs(impl_->object.SignedDistance(p1).distance)) {
      std::swap(p0, p1);
    }
    out.p_OA = p0;
    out.p_OB = p1;
    if (out.distance > 0) return out;
  }
  // Overlap: FCL 0.7's mesh penetration is unreliable; use the object's signed distance at the
  // hull vertices of A (deepest vertex inside).
  out.distance = 0;
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Matrix3Xd& v = shape.vertices();
  for (int i = 0; i < v.cols(); ++i) {
    const Eigen::Vector3d p = X_OA * Eigen::Vector3d(v.col(i));
    const SignedDistanceResult sd = impl_->object.SignedDistance(p);
    if (sd.distance < best) {
      best = sd.distance;
      out.p_OA = p;
      out.p_OB = sd.closest_point;
    }
  }
  if (request.enable_penetration && best < 0) out.distance = best;
  return out;
}

}  // namespace trigrasp::meshes
