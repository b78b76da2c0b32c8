#include "meshes/primitive_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "meshes/convex_hull.h"
#include "meshes/internal/geometry.h"
#include "meshes/internal/nearest_triangle.h"
#include "meshes/object_model.h"

namespace trigrasp::meshes {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Local rotation searches: accept a move only for a relative volume gain of 1e-6 and make at
// most kMaxRounds moves per step size (nearly round shapes would otherwise drift on noise).
constexpr double kMinGain = 1e-6;
constexpr int kMaxRounds = 12;

// Points used for fitting: the convex hull vertices (every enclosing convex primitive encloses
// the hull iff it encloses these).
struct FitInput {
  TriangleMesh hull;
  internal::NearestTriangleTree hull_tree;  // distances to the hull's surface
  std::vector<Eigen::Vector3d> points;
  // The points the searches for axes and rotations use: `points`, or every k-th of them when
  // there are more than FitOptions::search_points (the final fits always use all of them).
  const std::vector<Eigen::Vector3d>* search = nullptr;
  std::vector<Eigen::Vector3d> search_storage;
  double hull_volume = 0;
  Eigen::Matrix3d pca = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> directions;  // candidate axes (unit)
};

void AddDirection(std::vector<Eigen::Vector3d>* dirs, Eigen::Vector3d d, double min_angle) {
  d.normalize();
  for (const auto& e : *dirs) {
    if (std::abs(e.dot(d)) > std::cos(min_angle)) return;
  }
  dirs->push_back(d);
}

// The normals of the largest hull faces, merged within 3 degrees (each face joins the first
// bucket, in creation order, within 3 degrees of its normal or its opposite; faces visited by
// decreasing area; at most 400 buckets), by decreasing total area. The first matching bucket is
// looked up in a grid over the unit normals whose cells (0.06) exceed the chord of 3 degrees
// (2 sin 1.5 deg = 0.0524), so that it is among the 27 cells around the face normal or its
// opposite: the same buckets as a scan of all of them.
struct Bucket {
  Eigen::Vector3d n;
  double area;
};

std::vector<Bucket> FaceBuckets(const TriangleMesh& hull) {
  std::vector<std::pair<double, int>> faces;
  faces.reserve(hull.num_triangles());
  for (int t = 0; t < hull.num_triangles(); ++t) {
    const Eigen::Vector3d a = hull.vertices.col(hull.triangles(0, t));
    const Eigen::Vector3d b = hull.vertices.col(hull.triangles(1, t));
    const Eigen::Vector3d c = hull.vertices.col(hull.triangles(2, t));
    faces.emplace_back((b - a).cross(c - a).norm(), t);
  }
  std::sort(faces.rbegin(), faces.rend());
  const double cos3 = std::cos(3 * kDeg);
  constexpr double kCell = 0.06;
  constexpr int kCells = 35;  // ceil(2 / kCell) + 1 per axis
  auto cell_of = [&](double x) {
    return std::clamp(static_cast<int>(std::floor((x + 1) / kCell)), 0, kCells - 1);
  };
  std::vector<int> head(kCells * kCells * kCells, -1);
  std::vector<std::pair<int, int>> entries;  // (bucket, next entry)
  auto insert = [&](const Eigen::Vector3d& n, int bucket) {
    const int c = (cell_of(n.x()) * kCells + cell_of(n.y())) * kCells + cell_of(n.z());
    entries.emplace_back(bucket, head[c]);
    head[c] = static_cast<int>(entries.size()) - 1;
  };
  std::vector<Bucket> buckets;
  for (const auto& [area2, t] : faces) {
    const Eigen::Vector3d a = hull.vertices.col(hull.triangles(0, t));
    const Eigen::Vector3d b = hull.vertices.col(hull.triangles(1, t));
    const Eigen::Vector3d c = hull.vertices.col(hull.triangles(2, t));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    int first = -1;
    const int cx = cell_of(n.x()), cy = cell_of(n.y()), cz = cell_of(n.z());
    for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, kCells - 1); ++x) {
      for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, kCells - 1); ++y) {
        for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, kCells - 1); ++z) {
          for (int e = head[(x * kCells + y) * kCells + z]; e >= 0; e = entries[e].second) {
            const int k = entries[e].first;
            if ((first < 0 || k < first) && std::abs(buckets[k].n.dot(n)) > cos3) first = k;
          }
        }
      }
    }
    if (first >= 0) {
      buckets[first].area += area2;
    } else if (buckets.size() < 400) {
      const int k = static_cast<int>(buckets.size());
      buckets.push_back({n, area2});
      insert(n, k);
      insert(-n, k);
    }
  }
  std::sort(buckets.begin(), buckets.end(),
            [](const Bucket& x, const Bucket& y) { return x.area > y.area; });
  return buckets;
}

// The referenced vertices that can be hull vertices: all, less those strictly inside the
// polytope spanned by the extreme vertices in 26 directions (inside the hull, so not on it).
std::vector<Eigen::Vector3d> HullCandidates(const TriangleMesh& mesh,
                                            std::vector<Eigen::Vector3d>* extremes) {
  std::vector<char> used(mesh.num_vertices(), 0);
  for (int t = 0; t < mesh.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) used[mesh.triangles(k, t)] = 1;
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(std::count(used.begin(), used.end(), 1));
  for (int i = 0; i < mesh.num_vertices(); ++i)
    if (used[i]) pts.push_back(mesh.vertices.col(i));
  // One pass over the points for all 26 directions (the first point wins ties).
  std::array<Eigen::Vector3d, 26> dirs;
  for (int k = 0, c = 0; c < 27; ++c) {
    if (c != 13) dirs[k++] = Eigen::Vector3d(c / 9 - 1, c / 3 % 3 - 1, c % 3 - 1);
  }
  std::array<int, 26> best{};
  std::array<double, 26> best_value;
  for (int k = 0; k < 26; ++k) best_value[k] = pts.empty() ? 0.0 : pts[0].dot(dirs[k]);
  for (size_t i = 1; i < pts.size(); ++i) {
    for (int k = 0; k < 26; ++k) {
      const double v = pts[i].dot(dirs[k]);
      if (v > best_value[k]) best_value[k] = v, best[k] = static_cast<int>(i);
    }
  }
  std::vector<int> extreme(best.begin(), best.end());
  std::sort(extreme.begin(), extreme.end());
  extreme.erase(std::unique(extreme.begin(), extreme.end()), extreme.end());
  for (int i : extreme) extremes->push_back(pts[i]);
  if (extreme.size() < 4) return pts;
  Eigen::Matrix3Xd corners(3, static_cast<Eigen::Index>(extreme.size()));
  for (size_t i = 0; i < extreme.size(); ++i) corners.col(i) = pts[extreme[i]];
  Eigen::Matrix4Xd planes;
  try {
    planes = ComputeConvexHull(corners, "FitPrimitive").planes;
  } catch (const std::invalid_argument&) {
    return pts;  // flat extremes: nothing is strictly inside them
  }
  Eigen::AlignedBox3d box;
  for (const auto& p : pts) box.extend(p);
  const double margin = 1e-9 * box.diagonal().norm();  // far above the plane round-off
  std::vector<Eigen::Vector3d> kept;
  for (const auto& p : pts) {
    bool inside = true;
    for (Eigen::Index f = 0; f < planes.cols() && inside; ++f)
      inside = planes.col(f).head<3>().dot(p) + planes(3, f) < -margin;
    if (!inside) kept.push_back(p);
  }
  return kept;
}

void PrepareInput(const TriangleMesh& mesh, const FitOptions& options, FitInput* in) {
  ValidateMesh(mesh, "FitPrimitive");
  std::vector<Eigen::Vector3d> extremes;
  std::vector<Eigen::Vector3d> candidates = HullCandidates(mesh, &extremes);
  // Up to hull_points candidates: the exact hull, whose vertices are the points to enclose.
  // More: the hull of every k-th candidate and the extremes (inside the true hull, close to it
  // on a finely sampled surface), and every candidate is enclosed.
  std::vector<Eigen::Vector3d> hull_input;
  if (candidates.size() > static_cast<size_t>(options.hull_points)) {
    const size_t stride = (candidates.size() + options.hull_points - 1) / options.hull_points;
    for (size_t i = 0; i < candidates.size(); i += stride) hull_input.push_back(candidates[i]);
    hull_input.insert(hull_input.end(), extremes.begin(), extremes.end());
  }
  const std::vector<Eigen::Vector3d>& to_hull = hull_input.empty() ? candidates : hull_input;
  in->hull =
      ComputeConvexHull(Eigen::Map<const Eigen::Matrix3Xd>(
                            to_hull.data()->data(), 3, static_cast<Eigen::Index>(to_hull.size())),
                        "FitPrimitive")
          .mesh;
  if (hull_input.empty()) {
    for (int i = 0; i < in->hull.num_vertices(); ++i)
      in->points.push_back(in->hull.vertices.col(i));
  } else {
    in->points = std::move(candidates);
  }
  in->search = &in->points;
  if (in->points.size() > static_cast<size_t>(options.search_points)) {
    const size_t stride = (in->points.size() + options.search_points - 1) / options.search_points;
    for (size_t i = 0; i < in->points.size(); i += stride)
      in->search_storage.push_back(in->points[i]);
    in->search = &in->search_storage;
  }
  const TriangleMesh& hull = in->hull;
  const MeshMassProperties mp = ComputeMassProperties(hull, true);
  in->hull_volume = mp.volume;
  if (!(in->hull_volume > 0)) throw std::invalid_argument("FitPrimitive: the mesh has no volume");
  // Threads only pay off on larger hulls; the tree does not depend on them.
  in->hull_tree = internal::NearestTriangleTree(
      hull, hull.num_triangles() >= 20000 ? internal::AvailableThreads() : 1);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mp.inertia);
  in->pca = eig.eigenvectors();
  // Candidate axes: coordinate axes, principal axes, then the normals of the largest hull faces
  // (faces merged within 3 degrees, ranked by total area).
  for (int k = 0; k < 3; ++k) AddDirection(&in->directions, Eigen::Vector3d::Unit(k), 0.5 * kDeg);
  for (int k = 0; k < 3; ++k) AddDirection(&in->directions, in->pca.col(k), 0.5 * kDeg);
  const std::vector<Bucket> buckets = FaceBuckets(hull);
  for (size_t i = 0; i < buckets.size() && in->directions.size() < 40; ++i) {
    AddDirection(&in->directions, buckets[i].n, 2 * kDeg);
  }
}

// ---- Box ----

struct BoxFit {
  Eigen::Matrix3d R;  // columns: box axes
  Eigen::Vector3d lo, hi;
  double volume = std::numeric_limits<double>::infinity();
};

BoxFit BoxOnAxes(const std::vector<Eigen::Vector3d>& pts, const Eigen::Matrix3d& R) {
  BoxFit f;
  f.R = R;
  f.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  f.hi = -f.lo;
  for (const auto& p : pts) {
    const Eigen::Vector3d q = R.transpose() * p;
    f.lo = f.lo.cwiseMin(q);
    f.hi = f.hi.cwiseMax(q);
  }
  f.volume = (f.hi - f.lo).prod();
  return f;
}

// Box with one axis along n and the minimum-area rectangle of the projection.
BoxFit BoxAlong(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& n) {
  const Eigen::Matrix3d F = internal::FrameFromAxis(n);
  std::vector<Eigen::Vector2d> p2;
  p2.reserve(pts.size());
  for (const auto& p : pts) p2.emplace_back(p.dot(F.col(0)), p.dot(F.col(1)));
  const auto rect = internal::MinAreaRectangle(internal::ConvexHull2d(p2));
  Eigen::Matrix3d R;
  R.col(0) = rect.axis.x() * F.col(0) + rect.axis.y() * F.col(1);
  R.col(1) = F.col(2).cross(R.col(0));
  R.col(2) = F.col(2);
  return BoxOnAxes(pts, R);
}

Eigen::Matrix3d Rotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

BoxFit FitBox(const FitInput& in) {
  const std::vector<Eigen::Vector3d>& pts = *in.search;
  BoxFit best;
  for (const auto& d : in.directions) {
    BoxFit f = BoxAlong(pts, d);
    if (f.volume < best.volume) best = f;
  }
  // Local search: small rotations about the box axes.
  for (double step = 4 * kDeg; step > 0.05 * kDeg; step *= 0.5) {
    bool improved = true;
    for (int round = 0; improved && round < kMaxRounds; ++round) {
      improved = false;
      for (int k = 0; k < 3; ++k) {
        for (double s : {-1.0, 1.0}) {
          BoxFit f = BoxOnAxes(pts, Rotation(best.R.col(k), s * step) * best.R);
          if (f.volume < best.volume * (1 - kMinGain)) {
            best = f;
            improved = true;
          }
        }
      }
    }
  }
  if (in.search != &in.points) best = BoxOnAxes(in.points, best.R);
  return best;
}

// Signed permutation of the columns of R closest to the identity (z first), right-handed.
Eigen::Matrix3d AlignToObjectFrame(const Eigen::Matrix3d& R, Eigen::Vector3d* sizes) {
  Eigen::Matrix3d out;
  Eigen::Vector3d s;
  bool taken[3] = {false, false, false};
  for (int target : {2, 0, 1}) {
    int best = -1;
    double best_dot = -1;
    for (int k = 0; k < 3; ++k) {
      if (taken[k]) continue;
      const double d = std::abs(R(target, k));
      if (d > best_dot) {
        best_dot = d;
        best = k;
      }
    }
    taken[best] = true;
    out.col(target) = R.col(best) * (R(target, best) < 0 ? -1.0 : 1.0);
    s[target] = (*sizes)[best];
  }
  if (out.determinant() < 0) out.col(1) *= -1;
  *sizes = s;
  return out;
}

Primitive BoxPrimitive(const BoxFit& f) {
  Eigen::Vector3d sizes = f.hi - f.lo;
  const Eigen::Vector3d centre = f.R * (0.5 * (f.lo + f.hi));
  Primitive p;
  p.X_OP.linear() = AlignToObjectFrame(f.R, &sizes);
  p.X_OP.translation() = centre;
  p.shape = Box{sizes};
  return p;
}

// ---- Cylinder ----

struct CylFit {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0, height = 0;
  double volume = std::numeric_limits<double>::infinity();
};

CylFit CylinderAlong(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& axis) {
  const Eigen::Matrix3d F = internal::FrameFromAxis(axis);
  std::vector<Eigen::Vector2d> p2;
  p2.reserve(pts.size());
  double zlo = std::numeric_limits<double>::infinity(), zhi = -zlo;
  for (const auto& p : pts) {
    p2.emplace_back(p.dot(F.col(0)), p.dot(F.col(1)));
    const double z = p.dot(F.col(2));
    zlo = std::min(zlo, z);
    zhi = std::max(zhi, z);
  }
  const auto [c2, r] = internal::MinEnclosingCircle(p2);
  CylFit f;
  f.axis = F.col(2);
  f.radius = r;
  f.height = zhi - zlo;
  f.centre = c2.x() * F.col(0) + c2.y() * F.col(1) + 0.5 * (zlo + zhi) * F.col(2);
  f.volume = M_PI * r * r * f.height;
  return f;
}

CylFit FitCylinder(const FitInput& in, const Eigen::Matrix3d& box_axes) {
  CylFit best;
  std::vector<Eigen::Vector3d> dirs = in.directions;
  for (int k = 0; k < 3; ++k) AddDirection(&dirs, box_axes.col(k), 0.5 * kDeg);
  const std::vector<Eigen::Vector3d>& pts = *in.search;
  for (const auto& d : dirs) {
    CylFit f = CylinderAlong(pts, d);
    if (f.volume < best.volume) best = f;
  }
  for (double step = 4 * kDeg; step > 0.05 * kDeg; step *= 0.5) {
    bool improved = true;
    for (int round = 0; improved && round < kMaxRounds; ++round) {
      improved = false;
      const Eigen::Matrix3d F = internal::FrameFromAxis(best.axis);
      for (int k = 0; k < 2; ++k) {
        for (double s : {-1.0, 1.0}) {
          CylFit f = CylinderAlong(pts, Rotation(F.col(k), s * step) * best.axis);
          if (f.volume < best.volume * (1 - kMinGain)) {
            best = f;
            improved = true;
          }
        }
      }
    }
  }
  if (in.search != &in.points) best = CylinderAlong(in.points, best.axis);
  return best;
}

// Axis pointing "up": positive z component (ties: x, then y).
Eigen::Vector3d Upward(Eigen::Vector3d a) {
  for (int k : {2, 0, 1}) {
    if (std::abs(a[k]) > 1e-9) return a[k] < 0 ? Eigen::Vector3d(-a) : a;
  }
  return a;
}

Primitive CylinderPrimitive(const CylFit& f) {
  Primitive p;
  p.X_OP.linear() = internal::FrameFromAxis(Upward(f.axis));
  p.X_OP.translation() = f.centre;
  p.shape = Cylinder{f.radius, f.height};
  return p;
}

// ---- Cone / frustum ----

struct ConeFit {
  Primitive primitive;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // the search axis it was fitted along
  double volume = std::numeric_limits<double>::infinity();
};

// (z, r) of the points about the axis line through `centre` along unit `a`.
std::vector<Eigen::Vector2d> AxialRadial(const std::vector<Eigen::Vector3d>& pts,
                                         const Eigen::Vector3d& centre, const Eigen::Vector3d& a) {
  std::vector<Eigen::Vector2d> zr;
  zr.reserve(pts.size());
  for (const auto& p : pts) {
    const Eigen::Vector3d q = p - centre;
    const double z = q.dot(a);
    zr.emplace_back(z, (q - z * a).norm());
  }
  return zr;
}

double Alpha(const std::vector<Eigen::Vector2d>& zr, double beta) {
  double al = -std::numeric_limits<double>::infinity();
  for (const auto& v : zr) al = std::max(al, v.y() - beta * v.x());
  return al;
}

// Minimum-volume frustum on the axis line through the projection's enclosing-circle centre:
// r(z) = alpha(beta) + beta z with alpha(beta) = max_i (r_i - beta z_i); the volume is convex in
// beta (convex increasing function of the two end radii, each convex in beta), so golden-section
// search finds the exact optimum. The axis line, the height and the final alpha come from
// `all`, the search for beta uses `search` (the same points, or a subset of them).
ConeFit ConeAlong(const std::vector<Eigen::Vector3d>& search,
                  const std::vector<Eigen::Vector3d>& all, const Eigen::Vector3d& axis) {
  const CylFit cyl = CylinderAlong(all, axis);
  const Eigen::Vector3d a = cyl.axis;
  const std::vector<Eigen::Vector2d> zr = AxialRadial(search, cyl.centre, a);
  const double z0 = -0.5 * cyl.height, z1 = 0.5 * cyl.height;
  auto alpha = [&](double beta) { return Alpha(zr, beta); };
  auto volume = [&](double beta) {
    const double al = alpha(beta);
    const double r0 = std::max(0.0, al + beta * z0), r1 = std::max(0.0, al + beta * z1);
    return M_PI * (z1 - z0) * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
  };
  const double bmax = 4.0 * cyl.radius / std::max(cyl.height, 1e-12);
  double lo = -bmax, hi = bmax;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = volume(x1), f2 = volume(x2);
  for (int it = 0; it < 80; ++it) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = volume(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = volume(x2);
    }
  }
  const double beta = 0.5 * (lo + hi);
  const double al = &search == &all ? alpha(beta) : Alpha(AxialRadial(all, cyl.centre, a), beta);
  double rb = std::max(0.0, al + beta * z0), rt = std::max(0.0, al + beta * z1);
  Eigen::Vector3d up = a;
  if (rt > rb) {  // convention: bottom_radius >= top_radius
    std::swap(rb, rt);
    up = -a;
  }
  ConeFit f;
  f.axis = axis;
  f.primitive.X_OP.linear() = internal::FrameFromAxis(up);
  f.primitive.X_OP.translation() = cyl.centre;
  f.primitive.shape = Cone{rb, rt, cyl.height};
  f.volume = Volume(f.primitive.shape);
  return f;
}

ConeFit FitCone(const FitInput& in, const CylFit& cyl, const Eigen::Matrix3d& box_axes) {
  std::vector<Eigen::Vector3d> dirs;
  AddDirection(&dirs, cyl.axis, 0.5 * kDeg);
  for (int k = 0; k < 3; ++k) AddDirection(&dirs, in.pca.col(k), 0.5 * kDeg);
  for (int k = 0; k < 3; ++k) AddDirection(&dirs, box_axes.col(k), 0.5 * kDeg);
  for (int k = 0; k < 3; ++k) AddDirection(&dirs, Eigen::Vector3d::Unit(k), 0.5 * kDeg);
  ConeFit best;
  for (const auto& d : dirs) {
    ConeFit f = ConeAlong(*in.search, *in.search, d);
    if (f.volume < best.volume) best = f;
  }
  if (in.search != &in.points) best = ConeAlong(*in.search, in.points, best.axis);
  return best;
}

// ---- Scoring ----

// Area-uniform samples on the primitive's surface (deterministic), from a fine tessellation.
std::vector<Eigen::Vector3d> SampleSurface(const Primitive& p, int n) {
  const TriangleMesh m = Tessellate(p, 48);
  std::vector<double> cdf(m.num_triangles());
  double total = 0;
  for (int t = 0; t < m.num_triangles(); ++t) {
    const Eigen::Vector3d a = m.vertices.col(m.triangles(0, t));
    total += 0.5 * (Eigen::Vector3d(m.vertices.col(m.triangles(1, t))) - a)
                       .cross(Eigen::Vector3d(m.vertices.col(m.triangles(2, t))) - a)
                       .norm();
    cdf[t] = total;
  }
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double x = (i + u01(rng)) / n * total;  // stratified over the area
    const int t = static_cast<int>(std::lower_bound(cdf.begin(), cdf.end(), x) - cdf.begin());
    const int tt = std::min(t, m.num_triangles() - 1);
    double s = u01(rng), r = u01(rng);
    if (s + r > 1) {
      s = 1 - s;
      r = 1 - r;
    }
    const Eigen::Vector3d a = m.vertices.col(m.triangles(0, tt));
    const Eigen::Vector3d b = m.vertices.col(m.triangles(1, tt));
    const Eigen::Vector3d c = m.vertices.col(m.triangles(2, tt));
    out.push_back(a + s * (b - a) + r * (c - a));
  }
  return out;
}

FitCandidate Score(const FitInput& in, const Primitive& p, const FitOptions& options) {
  FitCandidate c;
  c.primitive = p;
  const double vp = Volume(p.shape);
  c.volume_ratio = std::min(1.0, in.hull_volume / vp);
  double sum = 0;
  const auto samples = SampleSurface(p, std::max(16, options.surface_samples));
  for (const auto& s : samples) {
    const double d = std::sqrt(in.hull_tree.Find(s, std::numeric_limits<double>::infinity()).d2);
    sum += d * d;
  }
  c.rms_distance = std::sqrt(sum / samples.size());
  c.fit_score = c.volume_ratio * std::exp(-c.rms_distance / Circumradius(p.shape));
  return c;
}

int ClassRank(const Shape& s) {
  // Simplest first: sphere, cylinder, box, cone.
  if (std::holds_alternative<Sphere>(s)) return 0;
  if (std::holds_alternative<Cylinder>(s)) return 1;
  if (std::holds_alternative<Box>(s)) return 2;
  return 3;
}

// Every class is admissible but a frustum that tapers by less than min_cone_taper.
bool Admissible(const FitCandidate& c, const FitOptions& options) {
  const auto* k = std::get_if<Cone>(&c.primitive.shape);
  return k == nullptr ||
         (k->bottom_radius - k->top_radius) / k->bottom_radius >= options.min_cone_taper;
}

// The simplest admissible candidate scoring at least `floor` (-1 if none).
int SimplestAdmissibleAbove(const std::vector<FitCandidate>& candidates, double floor,
                            const FitOptions& options) {
  int chosen = -1;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const FitCandidate& c = candidates[i];
    if (!(c.fit_score >= floor) || !Admissible(c, options)) continue;
    if (chosen < 0 ||
        ClassRank(c.primitive.shape) < ClassRank(candidates[chosen].primitive.shape)) {
      chosen = static_cast<int>(i);
    }
  }
  return chosen;
}

void Choose(FitResult* r, const FitOptions& options) {
  const auto& candidates = r->candidates;
  double top = -std::numeric_limits<double>::infinity(), top_admissible = top;
  for (const auto& c : candidates) {
    top = std::max(top, c.fit_score);
    if (Admissible(c, options)) top_admissible = std::max(top_admissible, c.fit_score);
  }
  int chosen = SimplestAdmissibleAbove(candidates, top - options.parsimony_margin, options);
  // Nothing admissible near the top: the best fit is a frustum that does not taper. Choose among
  // the admissible classes by the same rule, relative to the best of them.
  if (chosen < 0) {
    chosen =
        SimplestAdmissibleAbove(candidates, top_admissible - options.parsimony_margin, options);
  }
  // Box, sphere and cylinder are always admissible; only non-finite scores can leave none.
  if (chosen < 0) {
    throw std::invalid_argument("FitPrimitive: no candidate has a finite fit score");
  }
  r->best_index = chosen;
  r->best = candidates[chosen].primitive;
  r->fit_score = candidates[chosen].fit_score;
}

void CheckOptions(const FitOptions& options) {
  if (!(options.min_cone_taper >= 0 && options.min_cone_taper <= 1)) {
    throw std::invalid_argument("FitOptions.min_cone_taper must be in [0, 1]");
  }
  if (!(options.parsimony_margin >= 0 && options.parsimony_margin < 1)) {
    throw std::invalid_argument("FitOptions.parsimony_margin must be in [0, 1)");
  }
  if (options.surface_samples < 16) {
    throw std::invalid_argument("FitOptions.surface_samples must be >= 16");
  }
  if (options.search_points < 100) {
    throw std::invalid_argument("FitOptions.search_points must be >= 100");
  }
  if (options.hull_points < 100) {
    throw std::invalid_argument("FitOptions.hull_points must be >= 100");
  }
}

FitResult Fit(const FitInput& in, const FitOptions& options) {
  const BoxFit box = FitBox(in);
  const auto [sc, sr] = internal::MinEnclosingSphere(in.points);
  Primitive sphere;
  sphere.shape = Sphere{sr};
  sphere.X_OP.translation() = sc;
  const CylFit cyl = FitCylinder(in, box.R);
  const ConeFit cone = FitCone(in, cyl, box.R);
  FitResult r;
  r.candidates.push_back(Score(in, BoxPrimitive(box), options));
  r.candidates.push_back(Score(in, sphere, options));
  r.candidates.push_back(Score(in, CylinderPrimitive(cyl), options));
  r.candidates.push_back(Score(in, cone.primitive, options));
  Choose(&r, options);
  return r;
}

}  // namespace

FitResult FitPrimitive(const TriangleMesh& mesh, const FitOptions& options) {
  CheckOptions(options);
  FitInput in;
  PrepareInput(mesh, options, &in);
  return Fit(in, options);
}

FitResult FitPrimitive(const ObjectModel& object, const FitOptions& options) {
  CheckOptions(options);
  FitInput in;
  PrepareInput(object.mesh(), options, &in);
  FitResult r = Fit(in, options);
  if (const auto& a = object.analytic()) {
    // The object is this primitive: it replaces the fitted candidate of its class and is chosen.
    for (size_t i = 0; i < r.candidates.size(); ++i) {
      if (r.candidates[i].primitive.shape.index() == a->shape.index()) {
        r.candidates[i] = Score(in, *a, options);
        r.best_index = static_cast<int>(i);
        r.best = *a;
        r.fit_score = r.candidates[i].fit_score;
      }
    }
  }
  return r;
}

FitCandidate ScorePrimitive(const TriangleMesh& mesh, const Primitive& primitive,
                            const FitOptions& options) {
  CheckOptions(options);
  std::string error;
  if (!IsValidShape(primitive.shape, &error))
    throw std::invalid_argument("ScorePrimitive: " + error);
  FitInput in;
  PrepareInput(mesh, options, &in);
  return Score(in, primitive, options);
}

}  // namespace trigrasp::meshes
