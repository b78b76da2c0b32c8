#include "json/meshes_json.h"

#include <variant>

#include "json/output.h"

namespace trigrasp::json {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) {
  return nlohmann::json::array({JsonNumber(v.x()), JsonNumber(v.y()), JsonNumber(v.z())});
}

nlohmann::json PrimitivePose(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  return {{"position", Vec(X.translation())},
          {"quaternion", nlohmann::json::array({q.w(), q.x(), q.y(), q.z()})}};
}

nlohmann::json Dimensions(const meshes::Shape& shape) {
  nlohmann::json d = nlohmann::json::object();
  if (const auto* b = std::get_if<meshes::Box>(&shape)) d["size"] = Vec(b->size);
  if (const auto* s = std::get_if<meshes::Sphere>(&shape)) d["radius"] = s->radius;
  if (const auto* c = std::get_if<meshes::Cylinder>(&shape)) {
    d["radius"] = c->radius;
    d["height"] = c->height;
  }
  if (const auto* k = std::get_if<meshes::Cone>(&shape)) {
    d["bottom_radius"] = k->bottom_radius;
    d["top_radius"] = k->top_radius;
    d["height"] = k->height;
  }
  return d;
}

}  // namespace

nlohmann::json PrimitiveToJson(const meshes::Primitive& primitive) {
  return {{"primitive", meshes::PrimitiveName(primitive.shape)},
          {"dimensions", Dimensions(primitive.shape)},
          {"pose", PrimitivePose(primitive.X_OP)}};
}

nlohmann::json FitResultToJson(const meshes::FitResult& fit) {
  nlohmann::json j = PrimitiveToJson(fit.best);
  j["fit_score"] = JsonNumber(fit.fit_score);
  nlohmann::json candidates = nlohmann::json::array();
  for (const auto& c : fit.candidates) {
    nlohmann::json e = PrimitiveToJson(c.primitive);
    e["fit_score"] = JsonNumber(c.fit_score);
    e["volume_ratio"] = JsonNumber(c.volume_ratio);
    e["rms_distance"] = JsonNumber(c.rms_distance);
    candidates.push_back(e);
  }
  j["candidates"] = candidates;
  return j;
}

nlohmann::json ObjectInfoToJson(const meshes::ObjectModel& object) {
  const meshes::MeshLoadReport& r = object.report();
  const Eigen::AlignedBox3d b = object.bounds();
  const Eigen::Matrix3d axes = object.principal_axes();
  nlohmann::json j;
  j["source"] = object.source();
  j["triangles"] = object.mesh().num_triangles();
  j["vertices"] = object.mesh().num_vertices();
  j["watertight"] = r.watertight;
  j["closed"] = r.closed;
  j["center"] = Vec(object.center());
  j["torque_scale"] = JsonNumber(object.torque_scale());
  j["bounds"] = {{"min", Vec(b.min())}, {"max", Vec(b.max())}};
  j["volume"] = JsonNumber(object.volume());
  j["surface_area"] = JsonNumber(object.surface_area());
  j["principal_axes"] =
      nlohmann::json::array({Vec(axes.col(0)), Vec(axes.col(1)), Vec(axes.col(2))});
  j["shells"] = r.shells;
  j["boundary_edges"] = r.boundary_edges;
  j["non_manifold_edges"] = r.non_manifold_edges;
  j["inconsistent_edges"] = r.inconsistent_edges;
  j["self_intersections"] = r.self_intersections;
  j["degenerate_dropped"] = r.degenerate_dropped;
  j["warnings"] = r.warnings;
  j["analytic"] = object.analytic() ? PrimitiveToJson(*object.analytic()) : nlohmann::json(nullptr);
  return j;
}

}  // namespace trigrasp::json
