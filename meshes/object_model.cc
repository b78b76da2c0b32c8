#include "meshes/object_model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "meshes/data_directory.h"
#include "meshes/internal/geometry.h"
#include "meshes/internal/mesh_index.h"
#include "meshes/procedural.h"

namespace trigrasp::meshes {

struct ObjectModel::Impl {
  std::shared_ptr<const TriangleMesh> mesh;
  std::string source;
  MeshLoadReport report;
  std::optional<Primitive> analytic;
  // The ray caster and the distance field are built on first use (Queries()): loading, `info` and
  // fitting never need them. `built` is set (release) once both exist.
  mutable std::atomic<bool> built{false};
  mutable std::mutex build_mutex;
  mutable std::optional<MeshRayCaster> caster;
  mutable std::optional<MeshDistanceField> field;
  // The analysis' edge groups and triangle tree, until the query structures take them over.
  mutable std::unique_ptr<internal::MeshIndex> index;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double torque_scale = 0;
  Eigen::AlignedBox3d bounds;
  bool solid = false;
  double volume = 0;
  double area = 0;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();
};

namespace {

// Eigen-decomposition of a symmetric inertia: ascending moments, right-handed axes.
void PrincipalAxes(const Eigen::Matrix3d& inertia, Eigen::Matrix3d* axes,
                   Eigen::Vector3d* moments) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  *axes = eig.eigenvectors();
  *moments = eig.eigenvalues();
  if (axes->determinant() < 0) axes->col(2) *= -1;
}

double MaxVertexDistance(const TriangleMesh& mesh, const Eigen::Vector3d& c) {
  double r = 0;
  for (int t = 0; t < mesh.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k)
      r = std::max(r, (mesh.vertices.col(mesh.triangles(k, t)) - c).norm());
  return r;
}

// The ray caster and the distance field share the mesh; they are independent, so they are built
// at the same time on two threads when the machine has them (each build is deterministic).
// Both read the analysis' edge groups; the field takes its triangle tree. The analysis is
// released after the first attempt, so a retry after a failure builds everything afresh.
void BuildQueryStructures(const ObjectModel::Impl* impl) {
  const std::unique_ptr<internal::MeshIndex> owned = std::move(impl->index);
  internal::MeshIndex* index = owned.get();
  if (internal::AvailableThreads() > 1) {
    std::exception_ptr error;
    std::thread field([&] {
      try {
        impl->field.emplace(impl->mesh, index);
      } catch (...) {
        error = std::current_exception();
      }
    });
    try {
      impl->caster.emplace(impl->mesh, index != nullptr ? &index->edges : nullptr);
    } catch (...) {
      field.join();
      throw;
    }
    field.join();
    if (error) std::rethrow_exception(error);
  } else {
    impl->caster.emplace(impl->mesh, index != nullptr ? &index->edges : nullptr);
    impl->field.emplace(impl->mesh, index);
  }
}

// Whether p is inside a closed, outward-oriented surface: a ray from an inside point first meets
// a triangle it leaves through (normal along the ray), from an outside point one it enters or
// none. Three fixed oblique directions, so that a ray grazing a triangle (its normal nearly
// across the ray) is retried. 1 inside, 0 outside, -1 undecided (every ray grazed).
int SideByRays(const ObjectModel::Impl& m, const Eigen::Vector3d& p) {
  static constexpr double kDirections[3][3] = {
      {0.48, 0.6, 0.64}, {-0.64, 0.48, -0.6}, {0.6, -0.64, 0.48}};
  for (const auto& d : kDirections) {
    const Eigen::Vector3d dir(d[0], d[1], d[2]);
    const std::optional<RayHit> hit = m.caster->CastRay(p, dir);
    if (!hit) return 0;
    const double side = hit->face_normal.dot(dir);
    if (std::abs(side) >= 1e-3) return side > 0 ? 1 : 0;
  }
  return -1;
}

// The implementation with its query structures built (once, by the first caller; a failed build
// throws and is retried by the next call).
const ObjectModel::Impl& Queries(const ObjectModel::Impl& impl) {
  if (!impl.built.load(std::memory_order_acquire)) {
    const std::lock_guard<std::mutex> lock(impl.build_mutex);
    if (!impl.built.load(std::memory_order_relaxed)) {
      impl.caster.reset();
      impl.field.reset();
      BuildQueryStructures(&impl);
      impl.built.store(true, std::memory_order_release);
    }
  }
  return impl;
}

}  // namespace

ObjectModel::ObjectModel(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

ObjectModel ObjectModel::FromMesh(TriangleMesh mesh, std::string source) {
  ValidateMesh(mesh, "object '" + source + "'");
  auto index = std::make_unique<internal::MeshIndex>();
  MeshLoadReport report = internal::AnalyzeMesh(mesh, index.get());
  return internal::ObjectFromAnalysedMesh(std::move(mesh), std::move(source), std::move(report),
                                          std::move(index));
}

ObjectModel ObjectModel::FromMesh(TriangleMesh mesh, std::string source, MeshLoadReport report) {
  return internal::ObjectFromAnalysedMesh(std::move(mesh), std::move(source), std::move(report),
                                          nullptr);
}

ObjectModel internal::ObjectFromAnalysedMesh(TriangleMesh mesh, std::string source,
                                             MeshLoadReport report,
                                             std::unique_ptr<MeshIndex> index) {
  ValidateMesh(mesh, "object '" + source + "'");
  auto impl = std::make_shared<ObjectModel::Impl>();
  MeshMassProperties mp = ComputeMassProperties(mesh, true);
  if (report.closed && mp.volume < 0) {
    // Closed but inside out: flip every triangle so normals point outward. The edge groups
    // follow the corner order; the triangle tree does not.
    mesh.triangles.row(1).swap(mesh.triangles.row(2));
    report.warnings.push_back("triangles were oriented inward; orientation flipped");
    mp = ComputeMassProperties(mesh, true);
    if (index != nullptr) index->edges = internal::GroupEdges(mesh);
  }
  impl->solid = report.closed && mp.volume > 0;
  if (!impl->solid) mp = ComputeMassProperties(mesh, false);
  impl->volume = impl->solid ? mp.volume : 0.0;
  impl->area = mp.area;
  impl->center = impl->solid ? mp.volume_centroid : mp.surface_centroid;
  PrincipalAxes(mp.inertia, &impl->axes, &impl->moments);
  impl->torque_scale = MaxVertexDistance(mesh, impl->center);
  impl->bounds = MeshBounds(mesh);
  impl->mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
  impl->source = std::move(source);
  impl->report = std::move(report);
  impl->index = std::move(index);
  return ObjectModel(std::move(impl));
}

ObjectModel ObjectModel::FromPrimitive(const Primitive& primitive, std::string source,
                                       int resolution) {
  std::string error;
  if (!IsValidShape(primitive.shape, &error)) {
    throw std::invalid_argument("object '" + source + "': " + error);
  }
  auto impl = std::make_shared<Impl>();
  impl->mesh = std::make_shared<const TriangleMesh>(Tessellate(primitive, resolution));
  impl->index = std::make_unique<internal::MeshIndex>();
  impl->report = internal::AnalyzeMesh(*impl->mesh, impl->index.get());
  impl->analytic = primitive;
  impl->solid = true;
  impl->volume = Volume(primitive.shape);
  impl->area = SurfaceArea(primitive.shape);
  impl->center = primitive.X_OP.translation();
  impl->torque_scale = Circumradius(primitive.shape);
  impl->bounds = PrimitiveBounds(primitive);
  // Principal axes: the primitive's own axes, ordered by the moments of the tessellation.
  const MeshMassProperties mp = ComputeMassProperties(*impl->mesh, true);
  const Eigen::Matrix3d R = primitive.X_OP.linear();
  const Eigen::Vector3d diag = (R.transpose() * mp.inertia * R).diagonal();
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return diag[a] < diag[b]; });
  for (int k = 0; k < 3; ++k) {
    impl->axes.col(k) = R.col(order[k]);
    impl->moments[k] = diag[order[k]];
  }
  if (impl->axes.determinant() < 0) impl->axes.col(2) *= -1;
  impl->source = std::move(source);
  return ObjectModel(std::move(impl));
}

const TriangleMesh& ObjectModel::mesh() const { return *impl_->mesh; }
const std::string& ObjectModel::source() const { return impl_->source; }
const MeshLoadReport& ObjectModel::report() const { return impl_->report; }
Eigen::Vector3d ObjectModel::center() const { return impl_->center; }
double ObjectModel::torque_scale() const { return impl_->torque_scale; }
Eigen::AlignedBox3d ObjectModel::bounds() const { return impl_->bounds; }
bool ObjectModel::solid() const { return impl_->solid; }
double ObjectModel::volume() const { return impl_->volume; }
double ObjectModel::surface_area() const { return impl_->area; }
Eigen::Matrix3d ObjectModel::principal_axes() const { return impl_->axes; }
Eigen::Vector3d ObjectModel::principal_moments() const { return impl_->moments; }
const std::optional<Primitive>& ObjectModel::analytic() const { return impl_->analytic; }
const MeshRayCaster& ObjectModel::ray_caster() const { return *Queries(*impl_).caster; }
const MeshDistanceField& ObjectModel::distance_field() const { return *Queries(*impl_).field; }

std::optional<RayHit> ObjectModel::CastRay(const Eigen::Vector3d& origin,
                                           const Eigen::Vector3d& dir, double t_max) const {
  if (impl_->analytic) return IntersectRay(*impl_->analytic, origin, dir, t_max);
  return Queries(*impl_).caster->CastRay(origin, dir, t_max);
}

SignedDistanceResult ObjectModel::SignedDistance(const Eigen::Vector3d& p_OQ) const {
  if (impl_->analytic) return PrimitiveSignedDistance(*impl_->analytic, p_OQ);
  return Queries(*impl_).field->SignedDistance(p_OQ);
}

SignedDistanceResult ObjectModel::SignedDistance(const Eigen::Vector3d& p_OQ, double exact_below,
                                                 double relative_tolerance) const {
  if (impl_->analytic) return PrimitiveSignedDistance(*impl_->analytic, p_OQ);
  const Impl& m = Queries(*impl_);
  if (!m.solid) return m.field->SignedDistance(p_OQ);
  bool exact = false;
  SignedDistanceResult r = m.field->SignedDistance(p_OQ, exact_below, relative_tolerance, &exact);
  if (exact) return r;
  const int inside = SideByRays(m, p_OQ);
  if (inside < 0) return m.field->SignedDistance(p_OQ);
  if ((inside == 1) != (r.distance < 0)) {
    r.distance = -r.distance;
    r.gradient = -r.gradient;
  }
  return r;
}

bool ObjectModel::SignedDistanceBelow(const Eigen::Vector3d& p_OQ, double bound,
                                      SignedDistanceResult* out) const {
  if (!std::isfinite(bound))
    throw std::invalid_argument("SignedDistanceBelow: bound must be finite");
  auto below = [&](const SignedDistanceResult& r) {
    if (!(r.distance < bound)) return false;
    *out = r;
    return true;
  };
  if (impl_->analytic) return below(PrimitiveSignedDistance(*impl_->analytic, p_OQ));
  const Impl& m = Queries(*impl_);
  if (!m.solid) return below(m.field->SignedDistance(p_OQ));  // its side is its nearest surface's
  // A surface point nearer than |bound|: |d| < |bound|, the answer itself when bound > 0, and no
  // point that near can be below a bound <= 0.
  SignedDistanceResult near;
  if (m.field->SignedDistanceWithin(p_OQ, std::abs(bound), &near)) return below(near);
  // |d| >= |bound|: below it only when inside (for bound > 0 at any depth, else at least that
  // deep); the side of a closed mesh is settled with rays.
  const int inside = SideByRays(m, p_OQ);
  if (inside == 0) return false;
  return below(m.field->SignedDistance(p_OQ));
}

std::string BundledYcbFolder() { return DataDirectory() + "/meshes/data/ycb"; }

namespace {

bool HasMeshExtension(const std::string& s) {
  const size_t dot = s.find_last_of('.');
  if (dot == std::string::npos) return false;
  std::string ext = s.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "obj" || ext == "stl" || ext == "ply";
}

// "013_apple" or "apple" -> bundled file, or "" if none.
std::string FindBundled(const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path folder = BundledYcbFolder();
  if (fs::exists(folder / (name + ".obj"), ec)) return (folder / (name + ".obj")).string();
  std::string match;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string stem = entry.path().stem().string();
    const size_t us = stem.find('_');
    if (entry.path().extension() == ".obj" && us != std::string::npos &&
        stem.substr(us + 1) == name) {
      match = entry.path().string();
    }
  }
  return match;
}

}  // namespace

ObjectModel LoadObject(const std::string& path_or_spec, const MeshLoadOptions& options) {
  const bool built_in =
      LooksLikePrimitiveSpec(path_or_spec) || path_or_spec == "cup" || path_or_spec == "flask";
  if (built_in && options.scale != 0) {
    throw std::invalid_argument("object '" + path_or_spec +
                                "': scale applies to mesh files only (give the size in metres)");
  }
  if (LooksLikePrimitiveSpec(path_or_spec)) {
    return ObjectModel::FromPrimitive(ParsePrimitiveSpec(path_or_spec), path_or_spec);
  }
  if (path_or_spec == "cup") return ObjectModel::FromMesh(MakeCup(), "cup");
  if (path_or_spec == "flask") return ObjectModel::FromMesh(MakeFlask(), "flask");
  std::error_code ec;
  const bool is_file = std::filesystem::exists(path_or_spec, ec);
  std::string path = path_or_spec;
  if (!is_file && !HasMeshExtension(path_or_spec) && path_or_spec.find('/') == std::string::npos &&
      !path_or_spec.empty()) {
    path = FindBundled(path_or_spec);
    if (path.empty()) {
      throw std::invalid_argument(
          "object '" + path_or_spec +
          "': no such file, not a primitive spec (box:sx,sy,sz, sphere:r, cylinder:r,h, "
          "cone:rb,rt,h), not 'cup'/'flask' nor a bundled YCB name");
    }
  }
  MeshLoadReport report;
  std::unique_ptr<internal::MeshIndex> index;
  TriangleMesh mesh = internal::LoadMesh(path, options, &report, &index);
  return internal::ObjectFromAnalysedMesh(std::move(mesh), path_or_spec, std::move(report),
                                          std::move(index));
}

}  // namespace trigrasp::meshes
