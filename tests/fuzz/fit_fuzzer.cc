// libFuzzer target: meshes::FitPrimitive on closed meshes built from the input bytes: frusta
// tapering around FitOptions::min_cone_taper, thin-walled cups, stacks of nested cups, thin
// shells (an outer and an inward-facing inner surface), surfaces of revolution with arbitrary
// profiles and noisy tessellated primitives, each at a random pose and scale, fitted with random
// options. The mesh loaders rarely produce such shapes from fuzzed files, so this target builds
// them directly.
//
// Contract checked (meshes/primitive_fit.h): FitPrimitive returns or throws
// std::invalid_argument, nothing else; four candidates (box, sphere, cylinder, cone) with valid
// shapes, finite scores in [0, 1], each enclosing every mesh vertex (up to 1e-9 of the mesh
// size); the chosen candidate is one of them, admissible (a cone tapers by min_cone_taper) and
// within parsimony_margin of the best admissible score.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "meshes/internal/revolution.h"
#include "meshes/primitive_fit.h"
#include "meshes/primitives.h"
#include "meshes/triangle_mesh.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

namespace m = trigrasp::meshes;

// Reads the input as a stream of parameters; past its end every read is 0.
class Reader {
 public:
  Reader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  int Byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  // Uniform in [0, 1] from two bytes.
  double Unit() {
    const int hi = Byte(), lo = Byte();
    return (256 * hi + lo) / 65535.0;
  }
  double Range(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  double LogRange(double lo, double hi) { return lo * std::pow(hi / lo, Unit()); }
  int Int(int lo, int hi) { return lo + Byte() % (hi - lo + 1); }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

void OrientOutward(m::TriangleMesh* mesh) {
  if (m::ComputeMassProperties(*mesh, true).volume < 0) {
    mesh->triangles.row(1).swap(mesh->triangles.row(2));
  }
}

// Closed thin-walled cup: outer wall from r_bottom to r_top, rim, inner wall, inner bottom.
m::TriangleMesh Cup(double r_bottom, double r_top, double height, double wall, double z0,
                    int segments) {
  wall = std::min(wall, 0.45 * std::min({r_bottom, r_top, height}));
  const double slope = (r_top - r_bottom) / height;
  m::TriangleMesh cup = m::internal::RevolveProfile({{0, z0},
                                                     {r_bottom, z0},
                                                     {r_top, z0 + height},
                                                     {r_top - wall, z0 + height},
                                                     {r_bottom - wall + slope * wall, z0 + wall},
                                                     {0, z0 + wall}},
                                                    segments);
  OrientOutward(&cup);
  return cup;
}

m::TriangleMesh Build(Reader& in) {
  const int kind = in.Byte() % 6;
  const int segments = in.Int(8, 28);
  const double r = in.LogRange(0.005, 0.2), h = in.LogRange(0.005, 0.4);
  switch (kind) {
    case 0: {  // frustum tapering by up to 40 %, often near the 20 % threshold
      const double taper = in.Byte() % 2 ? in.Range(0.18, 0.22) : in.Range(0, 0.4);
      return m::Tessellate(m::Primitive{m::Cone{r, r * (1 - taper), h}}, segments);
    }
    case 1: {  // thin-walled cup
      const double taper = in.Range(-0.4, 0.4);
      return Cup(r, r * (1 - taper), h, r * in.LogRange(1e-4, 0.5), 0, segments);
    }
    case 2: {  // stack of nested cups, each shifted up (and a little sideways, tilted)
      const double taper = in.Range(-0.4, 0.4), wall = r * in.LogRange(1e-4, 0.3);
      const int cups = in.Int(2, 6);
      const double step = h * in.Range(0, 0.5), shift = r * in.Range(0, 0.05);
      m::TriangleMesh stack;
      for (int i = 0; i < cups; ++i) {
        m::TriangleMesh cup = Cup(r, r * (1 - taper), h, wall, step * i, segments);
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.translation().x() = shift * i;
        X.linear() = Eigen::AngleAxisd(in.Range(-0.05, 0.05), Eigen::Vector3d::UnitY()).matrix();
        m::AppendMesh(m::TransformMesh(cup, X), &stack);
      }
      return stack;
    }
    case 3: {  // thin shell: an ellipsoid and a slightly smaller inward-facing copy
      m::TriangleMesh outer = m::Tessellate(m::Primitive{m::Sphere{1.0}}, segments);
      const Eigen::Vector3d axes(r, r * in.LogRange(0.05, 1), h);
      m::TriangleMesh inner = outer;
      const double thickness = in.LogRange(1e-6, 0.3);
      outer.vertices = axes.asDiagonal() * outer.vertices;
      inner.vertices = ((1 - thickness) * axes).asDiagonal() * inner.vertices;
      inner.triangles.row(1).swap(inner.triangles.row(2));
      m::AppendMesh(inner, &outer);
      return outer;
    }
    case 4: {  // surface of revolution with an arbitrary profile (may cross itself)
      std::vector<Eigen::Vector2d> profile = {{0, 0}};
      const int rings = in.Int(1, 8);
      for (int i = 0; i < rings; ++i) profile.emplace_back(r * in.LogRange(1e-3, 1), h * in.Unit());
      profile.emplace_back(0, h * in.Unit());
      m::TriangleMesh mesh = m::internal::RevolveProfile(profile, segments);
      OrientOutward(&mesh);
      return mesh;
    }
    default: {  // tessellated box, cylinder or sphere with per-vertex noise
      const int which = in.Byte() % 3;
      const m::Shape shape = which == 0
                                 ? m::Shape(m::Box{Eigen::Vector3d(r, h, in.Range(0.01, 1) * r)})
                             : which == 1 ? m::Shape(m::Cylinder{r, h})
                                          : m::Shape(m::Sphere{r});
      m::TriangleMesh mesh = m::Tessellate(m::Primitive{shape}, segments);
      const double noise = in.LogRange(1e-9, 0.05);
      for (int i = 0; i < mesh.num_vertices(); ++i) {
        mesh.vertices.col(i) *= 1 + noise * in.Range(-1, 1);
      }
      return mesh;
    }
  }
}

double Taper(const m::Cone& k) { return (k.bottom_radius - k.top_radius) / k.bottom_radius; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Reader in(data, size);
  m::TriangleMesh mesh;
  try {
    mesh = Build(in);
  } catch (const std::invalid_argument&) {
    return 0;  // a shape the generators refuse (e.g. a tessellation below 1 um)
  }
  // Random pose and scale.
  Eigen::Quaterniond q(in.Range(-1, 1), in.Range(-1, 1), in.Range(-1, 1), in.Range(-1, 1));
  if (q.norm() < 1e-3) q = Eigen::Quaterniond::Identity();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = in.LogRange(0.05, 5) * q.normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(in.Range(-1, 1), in.Range(-1, 1), in.Range(-1, 1));
  mesh.vertices = (X.linear() * mesh.vertices).colwise() + X.translation();

  m::FitOptions options;
  options.parsimony_margin = in.Byte() % 2 ? 0.03 : in.Range(0, 0.5);
  options.min_cone_taper = in.Byte() % 2 ? 0.2 : in.Unit();
  options.surface_samples = in.Int(16, 80);  // few: the target checks robustness, not accuracy

  m::FitResult fit;
  try {
    fit = m::FitPrimitive(mesh, options);
  } catch (const std::invalid_argument&) {
    return 0;  // a flat or degenerate hull, named in the message
  }
  TRIGRASP_FUZZ_CHECK(fit.candidates.size() == 4);
  TRIGRASP_FUZZ_CHECK(fit.best_index >= 0 && fit.best_index < 4);
  const double size_scale = m::MeshBounds(mesh).diagonal().norm();
  double best_admissible = 0;
  for (int i = 0; i < 4; ++i) {
    const m::FitCandidate& c = fit.candidates[i];
    TRIGRASP_FUZZ_CHECK(static_cast<int>(c.primitive.shape.index()) == (i == 0   ? 0
                                                                        : i == 1 ? 1
                                                                        : i == 2 ? 2
                                                                                 : 3));
    TRIGRASP_FUZZ_CHECK(m::IsValidShape(c.primitive.shape, nullptr));
    TRIGRASP_FUZZ_CHECK(c.primitive.X_OP.matrix().allFinite());
    TRIGRASP_FUZZ_CHECK(std::isfinite(c.fit_score) && c.fit_score >= 0 && c.fit_score <= 1);
    TRIGRASP_FUZZ_CHECK(std::isfinite(c.volume_ratio) && c.volume_ratio > 0 && c.volume_ratio <= 1);
    TRIGRASP_FUZZ_CHECK(std::isfinite(c.rms_distance) && c.rms_distance >= 0);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const double d = m::PrimitiveSignedDistance(c.primitive, mesh.vertices.col(v)).distance;
      TRIGRASP_FUZZ_CHECK(d <= 1e-9 * size_scale);
    }
    const auto* k = std::get_if<m::Cone>(&c.primitive.shape);
    if (k == nullptr || Taper(*k) >= options.min_cone_taper) {
      best_admissible = std::max(best_admissible, c.fit_score);
    }
  }
  const m::FitCandidate& chosen = fit.candidates[fit.best_index];
  TRIGRASP_FUZZ_CHECK(fit.best.shape.index() == chosen.primitive.shape.index());
  TRIGRASP_FUZZ_CHECK(fit.best.X_OP.isApprox(chosen.primitive.X_OP, 0));
  TRIGRASP_FUZZ_CHECK(fit.fit_score == chosen.fit_score);
  if (const auto* k = std::get_if<m::Cone>(&chosen.primitive.shape)) {
    TRIGRASP_FUZZ_CHECK(Taper(*k) >= options.min_cone_taper);
  }
  TRIGRASP_FUZZ_CHECK(chosen.fit_score >= best_admissible - options.parsimony_margin);
  return 0;
}
