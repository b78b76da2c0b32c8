// libFuzzer target: meshes::LoadMesh on arbitrary file contents, and the object queries the
// planner runs on whatever it loads. Compiled once per format with TRIGRASP_FUZZ_EXT set to
// "obj", "stl" or "ply" (the loader picks the format from the extension).
//
// Contract checked (meshes/triangle_mesh.h, object_model.h, primitive_fit.h): bad input throws
// std::invalid_argument, nothing else; a loaded mesh has >= 1 triangle, finite coordinates and
// in-range indices; the object built from it has a finite center, a finite torque scale > 0, and
// finite ray hits and signed distances.

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "meshes/object_model.h"
#include "meshes/primitive_fit.h"
#include "meshes/signed_distance.h"
#include "meshes/triangle_mesh.h"
#include "tests/fuzz/fuzz_util.h"

#ifndef TRIGRASP_FUZZ_EXT
#error "define TRIGRASP_FUZZ_EXT (obj, stl or ply)"
#endif

namespace {

using trigrasp::meshes::MeshLoadReport;
using trigrasp::meshes::ObjectModel;
using trigrasp::meshes::TriangleMesh;

bool IsUnit(const Eigen::Vector3d& v) { return v.allFinite() && std::abs(v.norm() - 1) < 1e-6; }

void CheckObject(const TriangleMesh& mesh, const MeshLoadReport& report) {
  const ObjectModel object = ObjectModel::FromMesh(mesh, "fuzz", report);
  TRIGRASP_FUZZ_CHECK(object.center().allFinite());
  TRIGRASP_FUZZ_CHECK(std::isfinite(object.torque_scale()) && object.torque_scale() > 0);
  const Eigen::AlignedBox3d box = object.bounds();
  TRIGRASP_FUZZ_CHECK(box.min().allFinite() && box.max().allFinite());
  // Rays from outside the bounds towards the center, along the three axes and a diagonal.
  const double reach = 2 * box.diagonal().norm() + 1e-3;
  const Eigen::Vector3d dirs[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                  Eigen::Vector3d::UnitZ(), Eigen::Vector3d(1, 1, 1).normalized()};
  for (const Eigen::Vector3d& d : dirs) {
    const auto hit = object.CastRay(object.center() + reach * d, -d);
    if (hit) {
      TRIGRASP_FUZZ_CHECK(std::isfinite(hit->t) && hit->t >= 0);
      TRIGRASP_FUZZ_CHECK(hit->p_OH.allFinite());
      TRIGRASP_FUZZ_CHECK(IsUnit(hit->face_normal));
      TRIGRASP_FUZZ_CHECK(IsUnit(hit->smooth_normal));
      TRIGRASP_FUZZ_CHECK(hit->triangle >= 0 && hit->triangle < object.mesh().num_triangles());
    }
    const auto sd = object.SignedDistance(object.center() + 0.25 * reach * d);
    TRIGRASP_FUZZ_CHECK(std::isfinite(sd.distance));
    TRIGRASP_FUZZ_CHECK(sd.gradient.allFinite() && sd.closest_point.allFinite());
  }
  // Vertices inside the bounding box's six planes (the penetration query of the hand links): all
  // of them are, at a finite depth no larger than half the box's smallest extent.
  Eigen::Matrix4Xd planes(4, 6);
  for (int a = 0; a < 3; ++a) {
    planes.col(2 * a) << Eigen::Vector3d::Unit(a), -box.max()[a];
    planes.col(2 * a + 1) << -Eigen::Vector3d::Unit(a), box.min()[a];
  }
  const auto inside =
      object.distance_field().DeepestVertexInside(planes, Eigen::Isometry3d::Identity(), box);
  TRIGRASP_FUZZ_CHECK(std::isfinite(inside.depth) && inside.depth >= 0);
  TRIGRASP_FUZZ_CHECK(inside.depth <= 0.5 * box.sizes().minCoeff() * (1 + 1e-12));
  TRIGRASP_FUZZ_CHECK(inside.vertex >= -1 && inside.vertex < object.mesh().num_vertices());
  // The virtual primitive the planner fits (a flat or degenerate hull throws invalid_argument).
  trigrasp::meshes::FitOptions fit_options;
  fit_options.surface_samples = 64;  // few samples: the fuzzer checks robustness, not accuracy
  try {
    const auto fit = trigrasp::meshes::FitPrimitive(mesh, fit_options);
    TRIGRASP_FUZZ_CHECK(std::isfinite(fit.fit_score));
    TRIGRASP_FUZZ_CHECK(trigrasp::meshes::IsValidShape(fit.best.shape, nullptr));
    TRIGRASP_FUZZ_CHECK(fit.best.X_OP.matrix().allFinite());
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      trigrasp::fuzz::WriteScratchFile(std::string("input.") + TRIGRASP_FUZZ_EXT, data, size);
  TriangleMesh mesh;
  MeshLoadReport report;
  try {
    mesh = trigrasp::meshes::LoadMesh(path, {}, &report);
  } catch (const std::invalid_argument&) {
    return 0;  // rejected with a message: the documented outcome for bad input
  }
  TRIGRASP_FUZZ_CHECK(mesh.num_triangles() > 0);
  TRIGRASP_FUZZ_CHECK(mesh.vertices.allFinite());
  TRIGRASP_FUZZ_CHECK(mesh.triangles.minCoeff() >= 0);
  TRIGRASP_FUZZ_CHECK(mesh.triangles.maxCoeff() < mesh.num_vertices());
  TRIGRASP_FUZZ_CHECK(report.boundary_edges >= 0 && report.shells >= 1);
  TRIGRASP_FUZZ_CHECK(report.degenerate_dropped >= 0);
  // Object construction costs O(T log T); small meshes keep the fuzzer fast.
  if (mesh.num_triangles() <= 256) CheckObject(mesh, report);
  return 0;
}
