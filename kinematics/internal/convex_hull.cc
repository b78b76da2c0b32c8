#include "kinematics/internal/convex_hull.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "kinematics/internal/link_shape.h"
#include "meshes/convex_hull.h"

namespace trigrasp::kinematics::internal {

LinkHull BuildHull(const Eigen::Matrix3Xd& points, double spacing, const std::string& what) {
  if (points.cols() < 4) throw std::invalid_argument(what + ": fewer than 4 collision points");
  if (!points.allFinite()) throw std::invalid_argument(what + ": non-finite collision point");
  {
    const Eigen::Vector3d lo = points.rowwise().minCoeff(), hi = points.rowwise().maxCoeff();
    const double half_diagonal = 0.5 * (hi - lo).norm();
    if (half_diagonal > kMaxLinkRadius) {
      std::ostringstream msg;
      msg << what << ": collision geometry is " << std::setprecision(3) << 2 * half_diagonal
          << " m across (a hand link may span at most " << 2 * kMaxLinkRadius
          << " m; URDF lengths are metres: is it written in millimetres?)";
      throw std::invalid_argument(msg.str());
    }
  }
  LinkHull hull;
  // Mesh files repeat every vertex once per triangle corner: drop exact duplicates first
  // (Qhull is several times slower on them).
  std::vector<std::array<double, 3>> unique(points.cols());
  for (int i = 0; i < points.cols(); ++i) {
    unique[i] = {points(0, i), points(1, i), points(2, i)};
  }
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  if (unique.size() < 4) throw std::invalid_argument(what + ": fewer than 4 distinct points");
  const meshes::ConvexHull qhull =
      meshes::ComputeConvexHull(Eigen::Map<const Eigen::Matrix3Xd>(
                                    unique[0].data(), 3, static_cast<Eigen::Index>(unique.size())),
                                what);
  std::vector<Eigen::Vector3d> verts(qhull.mesh.num_vertices());
  for (int i = 0; i < qhull.mesh.num_vertices(); ++i) verts[i] = qhull.mesh.vertices.col(i);
  std::vector<std::array<int, 3>> tris(qhull.mesh.num_triangles());
  for (int t = 0; t < qhull.mesh.num_triangles(); ++t) {
    tris[t] = {qhull.mesh.triangles(0, t), qhull.mesh.triangles(1, t), qhull.mesh.triangles(2, t)};
  }
  hull.planes = qhull.planes;
  hull.vertices = qhull.mesh.vertices;
  hull.triangles = qhull.mesh.triangles;

  // Samples: vertices, points along each edge, and interior grid points of each triangle. The
  // number of grid points grows with hull area / spacing^2: for a huge link (a URDF written in
  // millimetres) or a tiny sample_spacing it would be millions, so the spacing grows until the
  // count is at most kMaxSampleCandidates (the bundled hands need at most a quarter of it and keep
  // the requested spacing exactly).
  // Grid steps along a segment of `length` (the cap below keeps it far from int overflow).
  auto steps = [](double length, double h) { return std::max(1.0, std::ceil(length / h)); };
  auto candidates = [&](double h) {
    double n = 0;
    std::set<std::pair<int, int>> seen;
    for (const auto& t : tris) {
      const Eigen::Vector3d &a = verts[t[0]], &b = verts[t[1]], &c = verts[t[2]];
      for (int e = 0; e < 3; ++e) {
        const int i0 = std::min(t[e], t[(e + 1) % 3]), i1 = std::max(t[e], t[(e + 1) % 3]);
        if (seen.insert({i0, i1}).second) n += steps((verts[i1] - verts[i0]).norm(), h) - 1;
      }
      const double k = steps(std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()}), h);
      n += (k - 1) * (k - 2) / 2;
    }
    return n;
  };
  for (double n = candidates(spacing); n > kMaxSampleCandidates; n = candidates(spacing)) {
    spacing *= std::isfinite(n) ? std::max(1.05, std::sqrt(n / kMaxSampleCandidates)) : 10.0;
  }
  std::vector<Eigen::Vector3d> samples(verts.begin(), verts.end());
  std::set<std::pair<int, int>> edges;
  for (const auto& t : tris) {
    const Eigen::Vector3d &a = verts[t[0]], &b = verts[t[1]], &c = verts[t[2]];
    for (int e = 0; e < 3; ++e) {
      const int i0 = std::min(t[e], t[(e + 1) % 3]), i1 = std::max(t[e], t[(e + 1) % 3]);
      if (!edges.insert({i0, i1}).second) continue;
      const int k = static_cast<int>(steps((verts[i1] - verts[i0]).norm(), spacing));
      for (int s = 1; s < k; ++s) {
        samples.push_back(verts[i0] + (verts[i1] - verts[i0]) * (double(s) / k));
      }
    }
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int k = static_cast<int>(steps(longest, spacing));
    for (int i = 1; i < k; ++i) {
      for (int j = 1; i + j < k; ++j) {
        samples.push_back(a + (b - a) * (double(i) / k) + (c - a) * (double(j) / k));
      }
    }
  }
  // Every hull vertex is kept (a convex hull's closest point to a plane is a vertex). The other
  // samples are thinned: at most one per cubic cell of 0.7 * spacing, and none in a cell that
  // already holds a vertex, so long thin facets do not pile up nearly coincident samples.
  const double cell = 0.7 * spacing;
  std::set<std::array<long, 3>> used;
  std::vector<Eigen::Vector3d> kept;
  for (size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector3d& p = samples[i];
    const std::array<long, 3> key = {std::lround(std::floor(p.x() / cell)),
                                     std::lround(std::floor(p.y() / cell)),
                                     std::lround(std::floor(p.z() / cell))};
    if (used.insert(key).second || i < verts.size()) kept.push_back(p);
  }
  // Group the samples by 1.5 cm cells (for pruned distance queries).
  constexpr double kGroupCell = 0.015;
  std::map<std::array<long, 3>, std::vector<Eigen::Vector3d>> groups;
  for (const auto& p : kept) {
    groups[{std::lround(std::floor(p.x() / kGroupCell)),
            std::lround(std::floor(p.y() / kGroupCell)),
            std::lround(std::floor(p.z() / kGroupCell))}]
        .push_back(p);
  }
  hull.samples.resize(3, kept.size());
  hull.group_center.resize(3, groups.size());
  hull.group_radius.resize(groups.size());
  int col = 0, g = 0;
  for (const auto& [key, pts] : groups) {
    hull.group_begin.push_back(col);
    Eigen::Vector3d lo = pts.front(), hi = pts.front();
    for (const auto& p : pts) {
      hull.samples.col(col++) = p;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    double r = 0;
    for (const auto& p : pts) r = std::max(r, (p - c).norm());
    hull.group_center.col(g) = c;
    hull.group_radius[g] = r;
    ++g;
  }
  hull.group_begin.push_back(col);

  const Eigen::Vector3d lo = hull.vertices.rowwise().minCoeff();
  const Eigen::Vector3d hi = hull.vertices.rowwise().maxCoeff();
  hull.center = 0.5 * (lo + hi);
  hull.radius = (hull.vertices.colwise() - hull.center).colwise().norm().maxCoeff();
  hull.shape = MakeLinkShape(hull);
  return hull;
}

}  // namespace trigrasp::kinematics::internal
