// Loading (OBJ, STL ascii/binary, PLY), validation errors, topology analysis, mass properties.
#include "meshes/triangle_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "meshes/primitives.h"
#include "tests/meshes/test_util.h"

namespace trigrasp::meshes {
namespace {

using testing::TempDir;
using testing::WriteText;

constexpr double kS = 0.05;  // tetrahedron leg (m): passes the unit check

// Outward-oriented tetrahedron (0,0,0), (s,0,0), (0,s,0), (0,0,s).
const int kTetFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
Eigen::Vector3d TetVertex(int i, double s = kS) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (i > 0) v[i - 1] = s;
  return v;
}

std::string TetObj(double s = kS) {
  std::ostringstream os;
  os.precision(17);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d v = TetVertex(i, s);
    os << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  }
  for (const auto& f : kTetFaces)
    os << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
  return os.str();
}

std::string TetAsciiStl() {
  std::ostringstream os;
  os.precision(17);
  os << "solid tet\n";
  for (const auto& f : kTetFaces) {
    os << " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d v = TetVertex(f[k]);
      os << "   vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
    os << "  endloop\n endfacet\n";
  }
  os << "endsolid tet\n";
  return os.str();
}

std::string TetBinaryStl(const std::string& header_text) {
  std::string data(80, ' ');
  std::memcpy(&data[0], header_text.data(), std::min<size_t>(80, header_text.size()));
  const std::uint32_t n = 4;
  data.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : kTetFaces) {
    const float zero[3] = {0, 0, 0};
    data.append(reinterpret_cast<const char*>(zero), 12);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f v = TetVertex(f[k]).cast<float>();
      data.append(reinterpret_cast<const char*>(v.data()), 12);
    }
    const std::uint16_t attr = 0;
    data.append(reinterpret_cast<const char*>(&attr), 2);
  }
  return data;
}

std::string TetPly() {
  std::ostringstream os;
  os.precision(17);
  os << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d v = TetVertex(i);
    os << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  }
  for (const auto& f : kTetFaces) os << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  return os.str();
}

// Every loader must give the tetrahedron: 4 vertices, 4 triangles, closed, volume s^3/6.
void ExpectTetrahedron(const std::string& path) {
  MeshLoadReport report;
  const TriangleMesh m = LoadMesh(path, {}, &report);
  EXPECT_EQ(m.num_vertices(), 4) << path;
  EXPECT_EQ(m.num_triangles(), 4) << path;
  EXPECT_TRUE(report.closed) << path;
  EXPECT_TRUE(report.watertight) << path;
  EXPECT_EQ(report.shells, 1);
  EXPECT_EQ(report.boundary_edges, 0);
  EXPECT_EQ(report.degenerate_dropped, 0);
  EXPECT_TRUE(report.warnings.empty());
  // Files hold floats at most (STL); 1e-7 relative covers float rounding of 0.05.
  const MeshMassProperties mp = ComputeMassProperties(m, true);
  EXPECT_NEAR(mp.volume, kS * kS * kS / 6, 1e-7 * kS * kS * kS) << path;
  EXPECT_TRUE(mp.volume_centroid.isApprox(Eigen::Vector3d::Constant(kS / 4), 1e-6)) << path;
}

TEST(LoadMeshTest, ObjKeepsIndexing) {
  TempDir dir("obj");
  WriteText(dir.File("tet.obj"), TetObj());
  ExpectTetrahedron(dir.File("tet.obj"));
  const TriangleMesh m = LoadMesh(dir.File("tet.obj"));
  for (int t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.triangles(k, t), kTetFaces[t][k]);
}

TEST(LoadMeshTest, ObjSlashesNegativeIndicesQuadsAndDuplicateVertices) {
  TempDir dir("obj2");
  // A unit-ish square as a quad with v/vt/vn references, plus a vertex duplicating (0,0,0)
  // used by a second triangle through a negative index: both must stay distinct vertices.
  WriteText(dir.File("q.obj"),
            "# comment\nv 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nvt 0 0\nvn 0 0 1\n"
            "f 1/1/1 2/1/1 3/1/1 4/1/1\nv 0 0 0\nf -1 3 4\n");
  MeshLoadReport report;
  const TriangleMesh m = LoadMesh(dir.File("q.obj"), {}, &report);
  EXPECT_EQ(m.num_vertices(), 5);
  ASSERT_EQ(m.num_triangles(), 3);  // quad fan-triangulated + the extra triangle
  EXPECT_EQ(m.triangles(0, 2), 4);  // the duplicate vertex, not welded to vertex 0
  EXPECT_FALSE(report.closed);
  EXPECT_GT(report.boundary_edges, 0);
}

TEST(LoadMeshTest, AsciiStlJoinsIdenticalCorners) {
  TempDir dir("stla");
  WriteText(dir.File("tet.stl"), TetAsciiStl());
  ExpectTetrahedron(dir.File("tet.stl"));
}

TEST(LoadMeshTest, BinaryStl) {
  TempDir dir("stlb");
  WriteText(dir.File("tet.stl"), TetBinaryStl("binary tetrahedron"));
  ExpectTetrahedron(dir.File("tet.stl"));
}

TEST(LoadMeshTest, BinaryStlWhoseHeaderStartsWithSolid) {
  TempDir dir("stls");
  WriteText(dir.File("tet.STL"), TetBinaryStl("solid but actually binary"));
  ExpectTetrahedron(dir.File("tet.STL"));
}

TEST(LoadMeshTest, AsciiPly) {
  TempDir dir("ply");
  WriteText(dir.File("tet.ply"), TetPly());
  ExpectTetrahedron(dir.File("tet.ply"));
}

TEST(LoadMeshTest, BundledYcbScanKeepsItsVertexCount) {
  // SOURCES.md: every bundled scan has 16384 triangles; the apple has 8194 vertices.
  MeshLoadReport report;
  const TriangleMesh m = LoadMesh(testing::YcbPath("013_apple"), {}, &report);
  EXPECT_EQ(m.num_triangles(), 16384);
  EXPECT_EQ(m.num_vertices(), 8194);
  EXPECT_TRUE(report.watertight);
}

// Asserts that `f` throws std::invalid_argument whose message contains every `parts`.
template <class F>
void ExpectInvalid(F f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(LoadMeshTest, BadInputsNameTheFile) {
  TempDir dir("bad");
  const std::string missing = dir.File("missing.obj");
  ExpectInvalid([&] { LoadMesh(missing); }, {missing, "cannot open"});

  WriteText(dir.File("tet.xyz"), TetObj());
  ExpectInvalid([&] { LoadMesh(dir.File("tet.xyz")); }, {"tet.xyz", "unsupported format"});

  WriteText(dir.File("points.obj"), "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\n");
  ExpectInvalid([&] { LoadMesh(dir.File("points.obj")); }, {"points.obj", "no triangles"});

  WriteText(dir.File("flat.obj"), "v 0 0 0\nv 0.1 0 0\nv 0.2 0 0\nf 1 2 3\nf 1 1 2\n");
  ExpectInvalid([&] { LoadMesh(dir.File("flat.obj")); }, {"flat.obj", "degenerate"});

  std::string nan_obj = TetObj();
  nan_obj.replace(nan_obj.find("v 0 0 0"), 7, "v nan 0 0");
  WriteText(dir.File("nan.obj"), nan_obj);
  ExpectInvalid([&] { LoadMesh(dir.File("nan.obj")); }, {"nan.obj", "NaN"});

  WriteText(dir.File("inf.obj"), TetObj() + "v inf 0 0\n");
  ExpectInvalid([&] { LoadMesh(dir.File("inf.obj")); }, {"inf.obj", "infinite"});

  WriteText(dir.File("index.obj"), TetObj() + "f 1 2 9\n");
  ExpectInvalid([&] { LoadMesh(dir.File("index.obj")); }, {"index.obj", "out of range"});

  // A PLY header that never ends (truncated file): assimp 5.2 would loop forever on it.
  WriteText(dir.File("truncated.ply"), "ply\nformat ascii 1.0\nelement vertex 4\n");
  ExpectInvalid([&] { LoadMesh(dir.File("truncated.ply")); }, {"truncated.ply", "end_header"});

  WriteText(dir.File("garbage.ply"), "this is not a ply file\n");
  ExpectInvalid([&] { LoadMesh(dir.File("garbage.ply")); }, {"garbage.ply"});
}

// Link collision geometry: every stored vertex, no indexing, no unit check.
TEST(LoadMeshVerticesTest, BinaryStlGivesEveryFacetCornerInFileOrder) {
  TempDir dir("verts_stl");
  WriteText(dir.File("tet.stl"), TetBinaryStl("solid header, binary body"));
  const Eigen::Matrix3Xd v = LoadMeshVertices(dir.File("tet.stl"));
  ASSERT_EQ(v.cols(), 12);
  for (int t = 0; t < 4; ++t) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d corner = TetVertex(kTetFaces[t][k]);
      for (int c = 0; c < 3; ++c) {  // the file's float, widened exactly
        EXPECT_EQ(v(c, 3 * t + k), static_cast<double>(static_cast<float>(corner[c])));
      }
    }
  }
}

TEST(LoadMeshVerticesTest, OtherFormatsGoThroughAssimpWithoutUnitCheck) {
  TempDir dir("verts_assimp");
  WriteText(dir.File("big.obj"), TetObj(100.0));  // 100 m: LoadMesh would refuse it
  const Eigen::Matrix3Xd v = LoadMeshVertices(dir.File("big.obj"));
  ASSERT_GE(v.cols(), 4);
  // assimp may repeat a vertex per face corner; every one is a tetrahedron corner.
  for (int i = 0; i < v.cols(); ++i) {
    double nearest = 1e300;
    for (int c = 0; c < 4; ++c)
      nearest = std::min(nearest, (v.col(i) - TetVertex(c, 100.0)).norm());
    EXPECT_LT(nearest, 1e-12) << v.col(i).transpose();
  }
  WriteText(dir.File("ascii.stl"), TetAsciiStl());
  EXPECT_EQ(LoadMeshVertices(dir.File("ascii.stl")).cols() % 3, 0);

  ExpectInvalid([&] { LoadMeshVertices(dir.File("missing.stl")); }, {"missing.stl", "cannot open"});
  WriteText(dir.File("garbage.dae"), "not a mesh\n");
  ExpectInvalid([&] { LoadMeshVertices(dir.File("garbage.dae")); }, {"garbage.dae"});
}

TEST(LoadMeshTest, UnitCheckAndScale) {
  TempDir dir("units");
  // 2 m legs: diagonal of the bounding box 2 sqrt(3) = 3.46 m > 2 m -> refused.
  WriteText(dir.File("big.obj"), TetObj(2.0));
  ExpectInvalid([&] { LoadMesh(dir.File("big.obj")); }, {"big.obj", "diagonal", "--scale"});
  // 4 mm legs: largest extent 0.004 m < 5 mm -> refused.
  WriteText(dir.File("small.obj"), TetObj(0.004));
  ExpectInvalid([&] { LoadMesh(dir.File("small.obj")); }, {"small.obj", "extent", "--scale"});
  // Millimetres with an explicit scale: 50 mm legs -> 0.05 m.
  WriteText(dir.File("mm.obj"), TetObj(50.0));
  MeshLoadOptions mm;
  mm.scale = 0.001;
  const TriangleMesh m = LoadMesh(dir.File("mm.obj"), mm);
  EXPECT_NEAR(MeshBounds(m).sizes().maxCoeff(), 0.05, 1e-15);
  // A given scale disables the check even when the result is tiny.
  MeshLoadOptions tiny;
  tiny.scale = 1e-3;
  EXPECT_NO_THROW(LoadMesh(dir.File("small.obj"), tiny));
  MeshLoadOptions bad;
  bad.scale = -1;
  ExpectInvalid([&] { LoadMesh(dir.File("mm.obj"), bad); }, {"mm.obj", "scale"});
}

TEST(LoadMeshTest, DegenerateTrianglesAreDroppedAndCounted) {
  TempDir dir("degenerate");
  // Tetrahedron + a repeated-index triangle + a zero-area (collinear) triangle on new vertices.
  WriteText(dir.File("d.obj"),
            TetObj() + "f 1 1 2\nv 0.01 0.01 0.01\nv 0.02 0.02 0.02\nv 0.03 0.03 0.03\nf 5 6 7\n");
  MeshLoadReport report;
  const TriangleMesh m = LoadMesh(dir.File("d.obj"), {}, &report);
  EXPECT_EQ(m.num_triangles(), 4);
  EXPECT_EQ(report.degenerate_dropped, 2);
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_NE(report.warnings.front().find("2 degenerate"), std::string::npos);
}

TriangleMesh Tetrahedron(const Eigen::Vector3d& offset) {
  TriangleMesh m;
  m.vertices.resize(3, 4);
  for (int i = 0; i < 4; ++i) m.vertices.col(i) = TetVertex(i) + offset;
  m.triangles.resize(3, 4);
  for (int t = 0; t < 4; ++t)
    m.triangles.col(t) = Eigen::Vector3i(kTetFaces[t][0], kTetFaces[t][1], kTetFaces[t][2]);
  return m;
}

TEST(AnalyzeMeshTest, OpenSurface) {
  TriangleMesh m = Tetrahedron(Eigen::Vector3d::Zero());
  m.triangles.conservativeResize(3, 3);  // remove the slanted face: its 3 edges become boundary
  const MeshLoadReport r = AnalyzeMesh(m);
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_FALSE(r.closed);
  EXPECT_FALSE(r.watertight);
}

TEST(AnalyzeMeshTest, FlippedTriangleIsInconsistent) {
  TriangleMesh m = Tetrahedron(Eigen::Vector3d::Zero());
  std::swap(m.triangles(1, 0), m.triangles(2, 0));
  const MeshLoadReport r = AnalyzeMesh(m);
  EXPECT_EQ(r.inconsistent_edges, 3);  // each edge of the flipped face
  EXPECT_FALSE(r.closed);
}

TEST(AnalyzeMeshTest, ShellsAndSelfIntersections) {
  TriangleMesh apart = Tetrahedron(Eigen::Vector3d::Zero());
  AppendMesh(Tetrahedron(Eigen::Vector3d(1, 0, 0)), &apart);
  MeshLoadReport r = AnalyzeMesh(apart);
  EXPECT_EQ(r.shells, 2);
  EXPECT_EQ(r.self_intersections, 0);
  EXPECT_TRUE(r.watertight);  // two closed, disjoint shells

  // Shifted by (s/4, s/4, s/4) the second tetrahedron's corner pokes through the first one's
  // slanted face: triangles cross.
  TriangleMesh crossing = Tetrahedron(Eigen::Vector3d::Zero());
  AppendMesh(Tetrahedron(Eigen::Vector3d::Constant(kS / 4)), &crossing);
  r = AnalyzeMesh(crossing);
  EXPECT_EQ(r.shells, 2);
  EXPECT_GT(r.self_intersections, 0);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.watertight);
}

TEST(MassPropertiesTest, BoxIsExact) {
  // A box tessellation is the exact surface, so volume, centroid and inertia are exact
  // (1e-12 relative: round-off only).
  Primitive p;
  p.shape = Box{Eigen::Vector3d(0.1, 0.2, 0.3)};
  p.X_OP.translation() = Eigen::Vector3d(0.01, -0.02, 0.03);
  const MeshMassProperties mp = ComputeMassProperties(Tessellate(p), true);
  const double V = 0.1 * 0.2 * 0.3;
  EXPECT_NEAR(mp.volume, V, 1e-12 * V);
  EXPECT_TRUE(mp.volume_centroid.isApprox(p.X_OP.translation(), 1e-12));
  const Eigen::Vector3d expected(V / 12 * (0.04 + 0.09), V / 12 * (0.01 + 0.09),
                                 V / 12 * (0.01 + 0.04));
  EXPECT_TRUE(mp.inertia.diagonal().isApprox(expected, 1e-10));
  EXPECT_NEAR(mp.inertia(0, 1), 0, 1e-12 * V);
  EXPECT_NEAR(mp.area, 2 * (0.02 + 0.06 + 0.03), 1e-14);
}

}  // namespace
}  // namespace trigrasp::meshes
