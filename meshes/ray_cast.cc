#include "meshes/ray_cast.h"

#include <embree3/rtcore.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "meshes/internal/edges.h"
#include "meshes/internal/embree_scene.h"
#include "meshes/internal/large_buffer.h"
#include "meshes/internal/normals.h"

namespace trigrasp::meshes {

// What a hit needs about its triangle besides its vertices: the unit face normal and the corner
// normals, one 96-byte record per triangle (3 of the 12 doubles on each of 2 cache lines at most).
struct PackedTriangle {
  double n[3];
  double corner[9];
};
constexpr int kPackedStride = sizeof(PackedTriangle) / sizeof(double);
static_assert(sizeof(PackedTriangle) == 12 * sizeof(double), "no padding");

struct MeshRayCaster::Impl {
  std::shared_ptr<const TriangleMesh> mesh;
  internal::LargeVector<PackedTriangle> packed;
  internal::EmbreeBuffers buffers;  // shared by both scenes
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;  // robust (watertight) traversal
  RTCScene fast = nullptr;   // default traversal; only for closed meshes (see CastRay)
  Eigen::Vector3d lo, hi;    // bounding box of the vertices

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (fast != nullptr) rtcReleaseScene(fast);
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
};

namespace {

// Closed for the parity argument of CastRay: every edge (by vertex index) used by exactly two
// triangles in opposite directions, except for the edges of zero-area cracks, i.e. cycles of
// unpaired edges around no area: the loader judges topology before dropping zero-area triangles,
// and dropping a sliver (a, b, c) with b on a-c leaves the unpaired cycle a-c-b-a (024_bowl and
// 025_mug have such slivers). A ray can slip through such a crack in either traversal; the parity
// check then sends it to the robust pass, which is all the fast pass has to preserve.
bool IsClosed(const TriangleMesh& mesh, const internal::EdgeGroups* known_edges) {
  // Each edge (by vertex index) must be used by two triangles in opposite directions, or by one
  // (unpaired, directed as that triangle uses it).
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.triangles(k, t) == mesh.triangles((k + 1) % 3, t)) return false;
    }
  }
  internal::EdgeGroups local;
  if (known_edges == nullptr) local = internal::GroupEdges(mesh);
  const internal::EdgeGroups& edges = known_edges != nullptr ? *known_edges : local;
  std::vector<std::pair<int, int>> unpaired;  // directed
  for (int g = 0; g < edges.num_groups(); ++g) {
    const int b = edges.group_begin[g], e = edges.group_begin[g + 1];
    if (e - b > 2) return false;  // non-manifold
    const int s0 = edges.slots[b];
    if (e - b == 2 &&
        internal::SlotStart(mesh, s0) == internal::SlotStart(mesh, edges.slots[b + 1])) {
      return false;  // flipped
    }
    if (e - b == 1)
      unpaired.emplace_back(internal::SlotStart(mesh, s0), internal::SlotEnd(mesh, s0));
  }
  std::sort(unpaired.begin(), unpaired.end());
  // Unpaired edges (sorted by start vertex): each start at most once, then follow the cycles.
  for (size_t i = 0; i + 1 < unpaired.size(); ++i) {
    if (unpaired[i].first == unpaired[i + 1].first) return false;
  }
  std::vector<char> used(unpaired.size(), 0);
  auto next = [&](int from) -> size_t {
    const auto it = std::lower_bound(unpaired.begin(), unpaired.end(), std::make_pair(from, -1));
    return it != unpaired.end() && it->first == from ? static_cast<size_t>(it - unpaired.begin())
                                                     : unpaired.size();
  };
  for (size_t i = 0; i < unpaired.size(); ++i) {
    if (used[i]) continue;
    const Eigen::Vector3d p0 = mesh.vertices.col(unpaired[i].first);
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    double perimeter = 0;
    size_t j = i;
    while (j < unpaired.size() && !used[j]) {
      used[j] = 1;
      const Eigen::Vector3d a = mesh.vertices.col(unpaired[j].first);
      const Eigen::Vector3d b = mesh.vertices.col(unpaired[j].second);
      area += (a - p0).cross(b - p0);
      perimeter += (b - a).norm();
      j = next(unpaired[j].second);
    }
    if (j != i) return false;  // not a cycle back to its start
    if (!(area.norm() <= 1e-9 * perimeter * perimeter)) return false;
  }
  return true;
}

}  // namespace

MeshRayCaster::MeshRayCaster(const TriangleMesh& mesh)
    : MeshRayCaster(std::make_shared<const TriangleMesh>(mesh)) {}

MeshRayCaster::MeshRayCaster(std::shared_ptr<const TriangleMesh> shared_mesh)
    : MeshRayCaster(std::move(shared_mesh), nullptr) {}

MeshRayCaster::MeshRayCaster(std::shared_ptr<const TriangleMesh> shared_mesh,
                             const internal::EdgeGroups* edges) {
  if (shared_mesh == nullptr) throw std::invalid_argument("MeshRayCaster: no mesh");
  const TriangleMesh& mesh = *shared_mesh;
  ValidateMesh(mesh, "MeshRayCaster");
  auto impl = std::make_shared<Impl>();
  impl->mesh = std::move(shared_mesh);
  impl->packed.resize(mesh.num_triangles());
  internal::ComputeMeshNormals(mesh, kSmoothNormalCreaseAngle, impl->packed.data()->n,
                               impl->packed.data()->corner, kPackedStride);
  // One build thread: the machine is shared and a 16k-triangle build takes milliseconds.
  impl->device = rtcNewDevice("threads=1");
  if (impl->device == nullptr) throw std::runtime_error("MeshRayCaster: rtcNewDevice failed");
  impl->buffers = internal::MakeEmbreeBuffers(mesh);
  // Build times for a 16k-triangle scan on this machine: robust 4 ms at either quality; default
  // traversal 4 ms at medium quality but 27 ms at high (spatial splits), for rays no faster
  // within the noise (+-3 %), hence medium for the first-pass scene.
  impl->scene = internal::BuildTriangleScene(impl->device, impl->buffers, RTC_SCENE_FLAG_ROBUST,
                                             RTC_BUILD_QUALITY_HIGH);
  impl->lo = mesh.vertices.rowwise().minCoeff();
  impl->hi = mesh.vertices.rowwise().maxCoeff();
  if (IsClosed(mesh, edges)) {
    impl->fast = internal::BuildTriangleScene(impl->device, impl->buffers, RTC_SCENE_FLAG_NONE,
                                              RTC_BUILD_QUALITY_MEDIUM);
  }
  if (rtcGetDeviceError(impl->device) != RTC_ERROR_NONE) {
    throw std::runtime_error("MeshRayCaster: Embree scene build failed");
  }
  impl_ = std::move(impl);
}

const TriangleMesh& MeshRayCaster::mesh() const { return *impl_->mesh; }

Eigen::Vector3d MeshRayCaster::FaceNormal(int triangle) const {
  return Eigen::Map<const Eigen::Vector3d>(impl_->packed[triangle].n);
}

Eigen::Vector3d MeshRayCaster::SmoothNormal(int triangle, const Eigen::Vector2d& bc) const {
  const PackedTriangle& p = impl_->packed[triangle];
  Eigen::Vector3d s = (1 - bc.x() - bc.y()) * Eigen::Map<const Eigen::Vector3d>(p.corner) +
                      bc.x() * Eigen::Map<const Eigen::Vector3d>(p.corner + 3) +
                      bc.y() * Eigen::Map<const Eigen::Vector3d>(p.corner + 6);
  const double len = s.norm();
  return len > 0 ? Eigen::Vector3d(s / len)
                 : Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(p.n));
}

namespace {

void Intersect(RTCScene scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& d, float tfar,
               RTCRayHit* rh) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
#if defined(__SSE2__)
  // Origin + tnear and direction + time as two 16-byte stores: Embree loads them as vectors, and
  // a vector load of four separate scalar stores cannot be forwarded (a stall of ~10 ns per ray).
  _mm_store_ps(&rh->ray.org_x, _mm_movelh_ps(_mm_cvtpd_ps(_mm_loadu_pd(origin.data())),
                                             _mm_cvtpd_ps(_mm_set_pd(0.0, origin.z()))));
  _mm_store_ps(&rh->ray.dir_x, _mm_movelh_ps(_mm_cvtpd_ps(_mm_loadu_pd(d.data())),
                                             _mm_cvtpd_ps(_mm_set_pd(0.0, d.z()))));
#else
  rh->ray.org_x = static_cast<float>(origin.x());
  rh->ray.org_y = static_cast<float>(origin.y());
  rh->ray.org_z = static_cast<float>(origin.z());
  rh->ray.tnear = 0.0f;
  rh->ray.dir_x = static_cast<float>(d.x());
  rh->ray.dir_y = static_cast<float>(d.y());
  rh->ray.dir_z = static_cast<float>(d.z());
  rh->ray.time = 0.0f;
#endif
  rh->ray.tfar = tfar;
  rh->ray.mask = static_cast<unsigned>(-1);  // Debian's Embree has ray masks enabled
  rh->ray.flags = 0;
  rh->ray.id = 0;
  rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh->hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &context, rh);
}

}  // namespace

std::optional<RayHit> MeshRayCaster::CastRay(const Eigen::Vector3d& origin,
                                             const Eigen::Vector3d& dir, double t_max) const {
  const double len2 = dir.squaredNorm();
  if (!(len2 > 0) || !std::isfinite(len2) || !origin.allFinite() || !(t_max >= 0)) {
    return std::nullopt;
  }
  const Eigen::Vector3d d = dir * (1 / std::sqrt(len2));
  const float tfar = std::isfinite(t_max) ? static_cast<float>(t_max) * (1 + 1e-6f) + 1e-9f
                                          : std::numeric_limits<float>::infinity();
  RTCRayHit rh;
  const PackedTriangle* pt = nullptr;
  const bool outside_box =
      (origin.array() < impl_->lo.array()).any() || (origin.array() > impl_->hi.array()).any();
  // First pass: Embree's default (faster, not watertight) traversal, for closed meshes and an
  // origin outside the bounding box, i.e. outside the surface. Along such a ray the crossings of a
  // closed, consistently oriented surface alternate front / back starting with a front face, so a
  // ray that slipped through a shared edge shows up as a back-face hit (or, after two slips, a
  // miss): only a front-face hit is accepted, anything else is cast again robustly. The first
  // pass ignores t_max so that a slip before t_max cannot turn into a miss. (Self-intersecting
  // parts, e.g. 025_mug's 6 crossing pairs, break the alternation only inside their overlap.)
  if (impl_->fast != nullptr && outside_box) {
    Intersect(impl_->fast, origin, d, std::numeric_limits<float>::infinity(), &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    pt = &impl_->packed[rh.hit.primID];
    // A front face: its outward normal points against the ray.
    if (!(Eigen::Map<const Eigen::Vector3d>(pt->n).dot(d) < 0)) pt = nullptr;
  }
  if (pt == nullptr) {
    Intersect(impl_->scene, origin, d, tfar, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    pt = &impl_->packed[rh.hit.primID];
    if (impl_->fast != nullptr && outside_box &&
        !(Eigen::Map<const Eigen::Vector3d>(pt->n).dot(d) < 0)) {
      // The robust traversal slipped as well: it does for ~0.3 % of the rays aimed exactly at a
      // vertex. A parallel ray 1e-5 bounding-box diagonals away hits the vertex's fan instead;
      // the refinement below then intersects the original ray with that triangle's plane (the
      // vertex lies on it). Kept only if it is a front face nearer than the back face.
      Eigen::Index axis = 0;  // the axis most perpendicular to the ray
      d.cwiseAbs().minCoeff(&axis);
      const Eigen::Vector3d side = d.cross(Eigen::Vector3d::Unit(axis)).normalized();
      RTCRayHit nudged;
      Intersect(impl_->scene, origin + 1e-5 * (impl_->hi - impl_->lo).norm() * side, d, tfar,
                &nudged);
      if (nudged.hit.geomID != RTC_INVALID_GEOMETRY_ID && nudged.ray.tfar < rh.ray.tfar) {
        const PackedTriangle* other = &impl_->packed[nudged.hit.primID];
        if (Eigen::Map<const Eigen::Vector3d>(other->n).dot(d) < 0) {
          rh = nudged;
          pt = other;
        }
      }
    }
  }

  // Refine in double precision: Moller-Trumbore on the one hit triangle (Embree works in float
  // on float vertices), one division. Kept only when it agrees with Embree's t (a ray grazing the
  // triangle's plane keeps Embree's values).
  const int tri = static_cast<int>(rh.hit.primID);
  const TriangleMesh& mesh = *impl_->mesh;
  const Eigen::Vector3d v0 = mesh.vertices.col(mesh.triangles(0, tri));
  const Eigen::Vector3d e1 = Eigen::Vector3d(mesh.vertices.col(mesh.triangles(1, tri))) - v0;
  const Eigen::Vector3d e2 = Eigen::Vector3d(mesh.vertices.col(mesh.triangles(2, tri))) - v0;
  const Eigen::Vector3d pv = d.cross(e2);
  const double det = e1.dot(pv);
  double t = rh.ray.tfar;
  double u = rh.hit.u, v = rh.hit.v;
  if (det * det > 1e-24 * e1.squaredNorm() * e2.squaredNorm()) {  // not grazing (sin > 1e-12)
    const double inv_det = 1 / det;
    const Eigen::Vector3d s = origin - v0;
    const Eigen::Vector3d qv = s.cross(e1);
    const double t_mt = e2.dot(qv) * inv_det;
    if (std::abs(t_mt - t) <= 1e-4 * (1 + t)) {
      t = t_mt;
      u = s.dot(pv) * inv_det;
      v = d.dot(qv) * inv_det;
    }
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
  // Barycentrics (u for vertex 1, v for vertex 2) clamped to the triangle.
  u = std::clamp(u, 0.0, 1.0);
  v = std::clamp(v, 0.0, 1.0 - u);
  std::optional<RayHit> out(std::in_place);
  RayHit& hit = *out;
  hit.t = t;
  hit.p_OH = origin + t * d;
  hit.triangle = tri;
  hit.barycentric = Eigen::Vector2d(u, v);
  hit.face_normal = Eigen::Map<const Eigen::Vector3d>(pt->n);
  const Eigen::Vector3d sn = (1 - u - v) * Eigen::Map<const Eigen::Vector3d>(pt->corner) +
                             u * Eigen::Map<const Eigen::Vector3d>(pt->corner + 3) +
                             v * Eigen::Map<const Eigen::Vector3d>(pt->corner + 6);
  const double sl2 = sn.squaredNorm();
  hit.smooth_normal = sl2 > 0 ? Eigen::Vector3d(sn * (1 / std::sqrt(sl2))) : hit.face_normal;
  return out;
}

}  // namespace trigrasp::meshes
