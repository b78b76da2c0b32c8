#include "meshes/ray_cast.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshes/internal/normals.h"

namespace trigrasp::meshes {

// Everything a hit needs about its triangle in one cache-aligned record (3 lines instead of ~7
// scattered loads): vertices, unit face normal, corner normals.
struct alignas(64) PackedTriangle {
  double v[9];
  double n[3];
  double corner[9];
};

struct MeshRayCaster::Impl {
  TriangleMesh mesh;
  internal::MeshNormals normals;
  std::vector<PackedTriangle> packed;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
};

MeshRayCaster::MeshRayCaster(const TriangleMesh& mesh) {
  ValidateMesh(mesh, "MeshRayCaster");
  auto impl = std::make_shared<Impl>();
  impl->mesh = mesh;
  impl->normals = internal::ComputeMeshNormals(mesh, kSmoothNormalCreaseAngle);
  impl->packed.resize(mesh.num_triangles());
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    PackedTriangle& p = impl->packed[t];
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) {
        p.v[3 * k + c] = mesh.vertices(c, mesh.triangles(k, t));
        p.corner[3 * k + c] = impl->normals.corner(c, 3 * t + k);
      }
      p.n[k] = impl->normals.face(k, t);
    }
  }
  // One build thread: the machine is shared and a 16k-triangle build takes milliseconds.
  impl->device = rtcNewDevice("threads=1");
  if (impl->device == nullptr) throw std::runtime_error("MeshRayCaster: rtcNewDevice failed");
  impl->scene = rtcNewScene(impl->device);
  rtcSetSceneFlags(impl->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.num_vertices()));
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(mesh.vertices(k, i));
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             mesh.num_triangles()));
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) idx[3 * t + k] = static_cast<unsigned>(mesh.triangles(k, t));
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl->scene);
  if (rtcGetDeviceError(impl->device) != RTC_ERROR_NONE) {
    throw std::runtime_error("MeshRayCaster: Embree scene build failed");
  }
  impl_ = std::move(impl);
}

const TriangleMesh& MeshRayCaster::mesh() const { return impl_->mesh; }

Eigen::Vector3d MeshRayCaster::FaceNormal(int triangle) const {
  return impl_->normals.face.col(triangle);
}

Eigen::Vector3d MeshRayCaster::SmoothNormal(int triangle, const Eigen::Vector2d& bc) const {
  return internal::InterpolateCornerNormals(impl_->normals, triangle, bc);
}

std::optional<RayHit> MeshRayCaster::CastRay(const Eigen::Vector3d& origin,
                                             const Eigen::Vector3d& dir, double t_max) const {
  const double len = dir.norm();
  if (!(len > 0) || !std::isfinite(len) || !origin.allFinite() || !(t_max >= 0)) {
    return std::nullopt;
  }
  const Eigen::Vector3d d = dir / len;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::isfinite(t_max) ? static_cast<float>(t_max) * (1 + 1e-6f) + 1e-9f
                                     : std::numeric_limits<float>::infinity();
  rh.ray.mask = static_cast<unsigned>(-1);  // Debian's Embree has ray masks enabled
  rh.ray.time = 0.0f;
  rh.ray.flags = 0;
  rh.ray.id = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;

  // Refine in double precision against the hit triangle's plane (Embree works in float).
  const int tri = static_cast<int>(rh.hit.primID);
  const PackedTriangle& pt = impl_->packed[tri];
  const Eigen::Map<const Eigen::Vector3d> a(pt.v), b(pt.v + 3), c(pt.v + 6);
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double denom = n.dot(d);
  double t = rh.ray.tfar;
  if (std::abs(denom) > 1e-12 * n.norm()) {
    const double t_plane = n.dot(a - origin) / denom;
    if (std::abs(t_plane - t) <= 1e-4 * (1 + t)) t = t_plane;
  }
  if (t > t_max || t < 0) {
    if (t > t_max && t <= t_max * (1 + 1e-6) + 1e-9) {
      t = t_max;
    } else if (t < 0) {
      t = 0;
    } else {
      return std::nullopt;
    }
  }
  RayHit hit;
  hit.t = t;
  hit.p_OH = origin + t * d;
  hit.triangle = tri;
  // Barycentrics of the refined point (u for vertex 1, v for vertex 2), clamped to the triangle.
  const double nn = n.squaredNorm();
  double u = rh.hit.u, v = rh.hit.v;
  if (nn > 0) {
    const Eigen::Vector3d ap = hit.p_OH - a;
    u = n.dot(ap.cross(c - a)) / nn;
    v = n.dot((b - a).cross(ap)) / nn;
    u = std::clamp(u, 0.0, 1.0);
    v = std::clamp(v, 0.0, 1.0 - u);
  }
  hit.barycentric = Eigen::Vector2d(u, v);
  hit.face_normal = Eigen::Map<const Eigen::Vector3d>(pt.n);
  const Eigen::Vector3d sn = (1 - u - v) * Eigen::Map<const Eigen::Vector3d>(pt.corner) +
                             u * Eigen::Map<const Eigen::Vector3d>(pt.corner + 3) +
                             v * Eigen::Map<const Eigen::Vector3d>(pt.corner + 6);
  const double sl = sn.norm();
  hit.smooth_normal = sl > 0 ? Eigen::Vector3d(sn / sl) : hit.face_normal;
  return hit;
}

}  // namespace trigrasp::meshes
