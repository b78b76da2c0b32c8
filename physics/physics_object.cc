#include "physics/physics_object.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <variant>

#include "meshes/primitives.h"

namespace trigrasp::physics {
namespace {

namespace fs = std::filesystem;

// Smallest piece volume accepted as a convex geom (1 mm^3): MuJoCo rejects flat hulls.
constexpr double kMinPieceVolume = 1e-9;

struct Group {
  std::string name;
  std::vector<int> face_vertices;  // global 0-based, 3 per triangle
};

// Parses an OBJ index ("12", "12/3", "12/3/4", "-1") into a 0-based global index.
int ParseObjIndex(const std::string& token, int num_vertices, const std::string& path,
                  int line_no) {
  const std::string head = token.substr(0, token.find('/'));
  int value = 0;
  try {
    size_t used = 0;
    value = std::stoi(head, &used);
    if (used != head.size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw std::invalid_argument("convex pieces file '" + path + "' line " +
                                std::to_string(line_no) + ": bad face index '" + token + "'");
  }
  const int index = value > 0 ? value - 1 : num_vertices + value;
  if (value == 0 || index < 0 || index >= num_vertices) {
    throw std::invalid_argument(
        "convex pieces file '" + path + "' line " + std::to_string(line_no) + ": face index " +
        token + " out of range (" + std::to_string(num_vertices) + " vertices so far)");
  }
  return index;
}

// Symmetric, positive definite (to a relative tolerance) inertia.
bool IsPositiveDefinite(const Eigen::Matrix3d& inertia) {
  if (!inertia.allFinite()) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (inertia + inertia.transpose()));
  const Eigen::Vector3d v = eig.eigenvalues();
  return v.minCoeff() > 1e-9 * std::max(v.maxCoeff(), 1e-300) && v.minCoeff() > 0;
}

// Inertia of a solid box of edge lengths e about its centre, per kg.
Eigen::Matrix3d BoxInertiaPerKg(const Eigen::Vector3d& e) {
  Eigen::Vector3d d((e.y() * e.y() + e.z() * e.z()) / 12.0, (e.x() * e.x() + e.z() * e.z()) / 12.0,
                    (e.x() * e.x() + e.y() * e.y()) / 12.0);
  return d.asDiagonal();
}

// Connected shells of a mesh: triangles sharing a vertex index (union-find).
std::vector<Eigen::Matrix3Xd> ShellVertexSets(const meshes::TriangleMesh& mesh) {
  const int nv = mesh.num_vertices();
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  };
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const int a = find(mesh.triangles(0, t));
    for (int k = 1; k < 3; ++k) {
      const int b = find(mesh.triangles(k, t));
      if (a != b) parent[b] = a;
    }
  }
  std::vector<char> used(nv, 0);
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) used[mesh.triangles(k, t)] = 1;
  }
  std::unordered_map<int, std::vector<int>> members;
  std::vector<int> order;
  for (int v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    const int root = find(v);
    auto [it, inserted] = members.try_emplace(root);
    if (inserted) order.push_back(root);
    it->second.push_back(v);
  }
  std::vector<Eigen::Matrix3Xd> out;
  for (int root : order) {
    const std::vector<int>& ids = members[root];
    if (ids.size() < 4) continue;
    Eigen::Matrix3Xd pts(3, static_cast<int>(ids.size()));
    for (size_t i = 0; i < ids.size(); ++i)
      pts.col(static_cast<int>(i)) = mesh.vertices.col(ids[i]);
    out.push_back(std::move(pts));
  }
  return out;
}

// The convex-piece file for a mesh source, or "" when none exists.
std::string FindConvexPieces(const std::string& source) {
  fs::path path(source);
  if (!fs::exists(path)) {
    // A bare bundled name (e.g. "013_apple") that LoadObject resolved into the YCB folder.
    const fs::path bundled = fs::path(meshes::BundledYcbFolder()) / (source + ".obj");
    if (!fs::exists(bundled)) return "";
    path = bundled;
  }
  const std::string stem = path.stem().string();
  std::vector<fs::path> candidates = {
      path.parent_path().parent_path() / "ycb_convex" / (stem + ".obj"),
      fs::path(meshes::BundledYcbFolder()).parent_path() / "ycb_convex" / (stem + ".obj")};
  for (const fs::path& c : candidates) {
    if (fs::exists(c)) return c.string();
  }
  return "";
}

}  // namespace

std::vector<meshes::TriangleMesh> ReadConvexPieces(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("convex pieces file '" + path + "' cannot be read");
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Group> groups;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    if (tag == "v") {
      Eigen::Vector3d p;
      if (!(ls >> p.x() >> p.y() >> p.z()) || !p.allFinite()) {
        throw std::invalid_argument("convex pieces file '" + path + "' line " +
                                    std::to_string(line_no) + ": bad vertex");
      }
      vertices.push_back(p);
    } else if (tag == "o" || tag == "g") {
      std::string name;
      ls >> name;
      groups.push_back({name, {}});
    } else if (tag == "f") {
      if (groups.empty()) groups.push_back({"default", {}});
      std::vector<int> poly;
      std::string token;
      while (ls >> token) {
        poly.push_back(ParseObjIndex(token, static_cast<int>(vertices.size()), path, line_no));
      }
      if (poly.size() < 3) {
        throw std::invalid_argument("convex pieces file '" + path + "' line " +
                                    std::to_string(line_no) + ": face with fewer than 3 vertices");
      }
      for (size_t k = 1; k + 1 < poly.size(); ++k) {
        groups.back().face_vertices.insert(groups.back().face_vertices.end(),
                                           {poly[0], poly[k], poly[k + 1]});
      }
    }
  }
  std::vector<meshes::TriangleMesh> pieces;
  for (const Group& g : groups) {
    if (g.face_vertices.empty()) continue;  // an empty group header (e.g. "g" before "o")
    std::unordered_map<int, int> local;
    std::vector<int> global_of_local;
    meshes::TriangleMesh piece;
    piece.triangles.resize(3, static_cast<int>(g.face_vertices.size() / 3));
    for (size_t i = 0; i < g.face_vertices.size(); ++i) {
      const int gi = g.face_vertices[i];
      auto [it, inserted] = local.try_emplace(gi, static_cast<int>(global_of_local.size()));
      if (inserted) global_of_local.push_back(gi);
      piece.triangles(static_cast<int>(i % 3), static_cast<int>(i / 3)) = it->second;
    }
    if (global_of_local.size() < 4) {
      throw std::invalid_argument("convex pieces file '" + path + "': group '" + g.name +
                                  "' has fewer than 4 vertices");
    }
    piece.vertices.resize(3, static_cast<int>(global_of_local.size()));
    for (size_t i = 0; i < global_of_local.size(); ++i) {
      piece.vertices.col(static_cast<int>(i)) = vertices[global_of_local[i]];
    }
    pieces.push_back(std::move(piece));
  }
  if (pieces.empty()) {
    throw std::invalid_argument("convex pieces file '" + path + "' has no group with faces");
  }
  return pieces;
}

PhysicsObject MakePhysicsObject(const meshes::ObjectModel& object) {
  PhysicsObject out;
  out.source = object.source();
  const meshes::TriangleMesh& mesh = object.mesh();

  // ---- Collision shapes ----
  std::vector<meshes::TriangleMesh> pieces;
  if (const auto& prim = object.analytic()) {
    out.collision_source = "primitive";
    ObjectShape shape;
    shape.X_OS = prim->X_OP;
    if (const auto* s = std::get_if<meshes::Sphere>(&prim->shape)) {
      shape.kind = ObjectShape::Kind::kSphere;
      shape.size = Eigen::Vector3d(s->radius, 0, 0);
    } else if (const auto* b = std::get_if<meshes::Box>(&prim->shape)) {
      shape.kind = ObjectShape::Kind::kBox;
      shape.size = b->size;
    } else if (const auto* c = std::get_if<meshes::Cylinder>(&prim->shape)) {
      shape.kind = ObjectShape::Kind::kCylinder;
      shape.size = Eigen::Vector3d(c->radius, c->height, 0);
    } else {
      // Cone / frustum: the tessellation's vertices lie on the exact surface; their hull is the
      // inscribed polyhedral frustum (64 segments: radius error r (1 - cos(pi/64)) = 0.12 %).
      shape.kind = ObjectShape::Kind::kConvex;
      shape.X_OS = Eigen::Isometry3d::Identity();
      shape.vertices = mesh.vertices;
    }
    out.shapes.push_back(std::move(shape));
  } else if (const std::string file = FindConvexPieces(object.source()); !file.empty()) {
    out.collision_source = "convex_pieces:" + file;
    pieces = ReadConvexPieces(file);
    for (const meshes::TriangleMesh& piece : pieces) {
      const meshes::MeshMassProperties mp = meshes::ComputeMassProperties(piece, true);
      if (std::abs(mp.volume) < kMinPieceVolume) continue;  // flat sliver: no collision volume
      ObjectShape shape;
      shape.kind = ObjectShape::Kind::kConvex;
      shape.vertices = piece.vertices;
      out.shapes.push_back(std::move(shape));
    }
  } else {
    out.collision_source = "shell_hulls";
    for (Eigen::Matrix3Xd& pts : ShellVertexSets(mesh)) {
      ObjectShape shape;
      shape.kind = ObjectShape::Kind::kConvex;
      shape.vertices = std::move(pts);
      out.shapes.push_back(std::move(shape));
    }
  }
  if (out.shapes.empty()) {
    throw std::invalid_argument("object '" + out.source + "': no collision shape with volume");
  }

  // ---- Inertia (uniform density, per kg) ----
  if (object.solid() && object.volume() > 0) {
    const Eigen::Matrix3d R = object.principal_axes();
    const Eigen::Vector3d moments = object.principal_moments() / object.volume();
    out.com_O = object.center();
    out.inertia_per_kg = R * moments.asDiagonal() * R.transpose();
    out.inertia_source = "mesh_volume";
  }
  if (out.inertia_source.empty() && !pieces.empty()) {
    // Sum of the pieces as solids (their small overlaps count twice).
    double volume = 0;
    Eigen::Vector3d first = Eigen::Vector3d::Zero();
    std::vector<meshes::MeshMassProperties> props;
    for (const meshes::TriangleMesh& piece : pieces) {
      meshes::MeshMassProperties mp = meshes::ComputeMassProperties(piece, true);
      if (std::abs(mp.volume) < kMinPieceVolume) continue;
      if (mp.volume < 0) {  // inward-oriented piece: flip the signed integrals
        mp.volume = -mp.volume;
        mp.inertia = -mp.inertia;
      }
      volume += mp.volume;
      first += mp.volume * mp.volume_centroid;
      props.push_back(mp);
    }
    if (volume > 0) {
      const Eigen::Vector3d com = first / volume;
      Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
      for (const meshes::MeshMassProperties& mp : props) {
        const Eigen::Vector3d r = mp.volume_centroid - com;  // parallel-axis theorem
        inertia += mp.inertia +
                   mp.volume * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
      }
      out.com_O = com;
      out.inertia_per_kg = inertia / volume;
      out.inertia_source = "convex_pieces_volume";
    }
  }
  if (out.inertia_source.empty() || !IsPositiveDefinite(out.inertia_per_kg)) {
    const Eigen::AlignedBox3d box = object.bounds();
    out.com_O = object.center();
    out.inertia_per_kg = BoxInertiaPerKg(box.sizes().cwiseMax(1e-3));
    out.inertia_source = "bounding_box";
  }
  return out;
}

PhysicsObject LoadPhysicsObject(const std::string& source) {
  return MakePhysicsObject(meshes::LoadObject(source));
}

}  // namespace trigrasp::physics
