#include "meshes/procedural.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshes/internal/revolution.h"

namespace trigrasp::meshes {
namespace {

void RequirePositive(double v, const char* field) {
  if (!(std::isfinite(v) && v > 0)) {
    throw std::invalid_argument(std::string(field) + " must be finite and > 0, got " +
                                std::to_string(v));
  }
}

void RequireResolution(int resolution, const char* field) {
  if (resolution < 8) {
    throw std::invalid_argument(std::string(field) + " must be >= 8, got " +
                                std::to_string(resolution));
  }
}

// Flips every triangle when the shell's signed volume is negative.
void OrientOutward(TriangleMesh* m) {
  if (ComputeMassProperties(*m, true).volume < 0) m->triangles.row(1).swap(m->triangles.row(2));
}

// Closed tube around the centre-line points c[k] (frames N[k], B = N x T), capped at both ends.
TriangleMesh Tube(const std::vector<Eigen::Vector3d>& c, const std::vector<Eigen::Vector3d>& n,
                  const std::vector<Eigen::Vector3d>& b, double radius, int around) {
  const int rings = static_cast<int>(c.size());
  TriangleMesh m;
  m.vertices.resize(3, rings * around + 2);
  for (int k = 0; k < rings; ++k) {
    for (int j = 0; j < around; ++j) {
      const double phi = 2 * M_PI * j / around;
      m.vertices.col(k * around + j) =
          c[k] + radius * (std::cos(phi) * n[k] + std::sin(phi) * b[k]);
    }
  }
  const int start = rings * around, end = start + 1;
  m.vertices.col(start) = c.front();
  m.vertices.col(end) = c.back();
  std::vector<Eigen::Vector3i> tris;
  auto v = [&](int k, int j) { return k * around + (j % around); };
  for (int k = 0; k + 1 < rings; ++k) {
    for (int j = 0; j < around; ++j) {
      tris.emplace_back(v(k, j), v(k + 1, j), v(k + 1, j + 1));
      tris.emplace_back(v(k, j), v(k + 1, j + 1), v(k, j + 1));
    }
  }
  for (int j = 0; j < around; ++j) {
    tris.emplace_back(start, v(0, j), v(0, j + 1));
    tris.emplace_back(end, v(rings - 1, j + 1), v(rings - 1, j));
  }
  m.triangles.resize(3, static_cast<int>(tris.size()));
  for (size_t t = 0; t < tris.size(); ++t) m.triangles.col(t) = tris[t];
  OrientOutward(&m);
  return m;
}

}  // namespace

TriangleMesh MakeCup(const CupOptions& o) {
  RequirePositive(o.radius, "CupOptions.radius");
  RequirePositive(o.height, "CupOptions.height");
  RequirePositive(o.handle_radius, "CupOptions.handle_radius");
  RequirePositive(o.handle_tube, "CupOptions.handle_tube");
  RequireResolution(o.resolution, "CupOptions.resolution");
  if (o.handle_tube >= 0.5 * o.handle_radius) {
    throw std::invalid_argument("CupOptions.handle_tube must be < handle_radius / 2");
  }
  if (o.handle_radius + o.handle_tube >= 0.5 * o.height) {
    throw std::invalid_argument("CupOptions.handle_radius + handle_tube must be < height / 2");
  }
  // Body: closed cylinder standing on z = 0.
  TriangleMesh cup = internal::RevolveProfile(
      {{0, 0}, {o.radius, 0}, {o.radius, o.height}, {0, o.height}}, o.resolution);
  // Handle: a tube along a half circle in the xz-plane centred on the wall at mid-height. Its
  // capped ends lie in the plane x = radius, tangent to the body along the body's vertex line
  // at y = 0: two closed shells that touch without overlapping (the union volume is exact).
  const double theta_end = 0.5 * M_PI;
  const int along = std::max(8, o.resolution / 2);
  const int around = std::max(8, o.resolution / 4);
  std::vector<Eigen::Vector3d> c, n, b;
  for (int k = 0; k <= along; ++k) {
    const double th = -theta_end + 2 * theta_end * k / along;
    const Eigen::Vector3d radial(std::cos(th), 0, std::sin(th));
    c.push_back(Eigen::Vector3d(o.radius, 0, 0.5 * o.height) + o.handle_radius * radial);
    n.push_back(radial);
    b.push_back(Eigen::Vector3d::UnitY());
  }
  AppendMesh(Tube(c, n, b, o.handle_tube, around), &cup);
  return cup;
}

TriangleMesh MakeFlask(const FlaskOptions& o) {
  RequirePositive(o.base_radius, "FlaskOptions.base_radius");
  RequirePositive(o.base_height, "FlaskOptions.base_height");
  RequirePositive(o.shoulder_height, "FlaskOptions.shoulder_height");
  RequirePositive(o.neck_radius, "FlaskOptions.neck_radius");
  RequirePositive(o.neck_height, "FlaskOptions.neck_height");
  RequireResolution(o.resolution, "FlaskOptions.resolution");
  if (o.neck_radius >= o.base_radius) {
    throw std::invalid_argument("FlaskOptions.neck_radius must be < base_radius");
  }
  const double z1 = o.base_height, z2 = z1 + o.shoulder_height, z3 = z2 + o.neck_height;
  return internal::RevolveProfile({{0, 0},
                                   {o.base_radius, 0},
                                   {o.base_radius, z1},
                                   {o.neck_radius, z2},
                                   {o.neck_radius, z3},
                                   {0, z3}},
                                  o.resolution);
}

}  // namespace trigrasp::meshes
