// The PLY checks (meshes/internal/ply_check): the body is walked with the header's layout before
// assimp reads it. assimp 5.2 takes list counts as given, and a 351-byte ASCII file whose count
// token it misread as 74,565,404 took > 120 s and 14 GB in the release build (found by
// fuzz_mesh_ply). A corrupt or truncated body is an error naming the file; well-formed ASCII and
// binary files load.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {
namespace {

std::string Temp(const std::string& name) {
  return ::testing::TempDir() + "/trigrasp_plybody_" + name;
}

// A 5 cm tetrahedron as PLY, face list counts of type `count_type`, in `format`.
std::string TetPly(const std::string& format, const std::string& count_type = "uchar") {
  std::string h = "ply\nformat " + format +
                  " 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 4\nproperty list " +
                  count_type + " int vertex_indices\nend_header\n";
  const float v[4][3] = {{0, 0, 0}, {0.05f, 0, 0}, {0, 0.05f, 0}, {0, 0, 0.05f}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  if (format == "ascii") {
    for (const auto& p : v) {
      h += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    }
    for (const auto& t : f) {
      h += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
           "\n";
    }
    return h;
  }
  const bool big = format == "binary_big_endian";
  auto put = [&](const void* p, int n) {
    const char* c = static_cast<const char*>(p);
    for (int k = 0; k < n; ++k) h += c[big ? n - 1 - k : k];  // this machine is little-endian
  };
  for (const auto& p : v) {
    for (float x : p) put(&x, 4);
  }
  for (const auto& t : f) {
    const std::uint32_t n = 3;
    put(&n, count_type == "uchar" ? 1 : 4);
    for (int i : t) put(&i, 4);
  }
  return h;
}

std::string Write(const std::string& name, const std::string& bytes) {
  const std::string path = Temp(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

void ExpectRejected(const std::string& path, const std::string& phrase) {
  try {
    LoadMesh(path);
    ADD_FAILURE() << path << " loaded";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(phrase), std::string::npos) << what;
  }
  std::remove(path.c_str());
}

TEST(PlyBody, WellFormedAsciiAndBinaryFilesLoad) {
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    for (const std::string count_type : {"uchar", "uint"}) {
      SCOPED_TRACE(format + " " + count_type);
      const std::string path = Write("tet.ply", TetPly(format, count_type));
      MeshLoadReport report;
      const TriangleMesh m = LoadMesh(path, {}, &report);
      EXPECT_EQ(m.num_triangles(), 4);
      EXPECT_EQ(m.num_vertices(), 4);
      EXPECT_TRUE(report.closed);
      std::remove(path.c_str());
    }
  }
}

TEST(PlyBody, FuzzReproducerWithAMisreadListCountIsRejectedAtOnce) {
  // tests/fuzz/crashes/mesh_ply/face_count_beyond_file_size.ply: the count token of face row 2
  // is "4444444444444444444444444" (assimp wrapped it to 74,565,404 indices).
  const std::string src = std::string(TRIGRASP_SOURCE_DIR) +
                          "/tests/fuzz/crashes/mesh_ply/face_count_beyond_file_size.ply";
  std::ifstream in(src, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes.size(), 351u);
  // Its vertex row 7 runs into the face data (no line break): 7 values where 3 are declared.
  ExpectRejected(Write("misread.ply", bytes),
                 "element 'vertex' row 7: 7 values on the line, the header declares 3");
}

TEST(PlyBody, CountsBeyondTheDataAreRejected) {
  // Binary: a uint list count of 4e9 in a 160-byte file.
  for (const std::string format : {"binary_little_endian", "binary_big_endian"}) {
    std::string bytes = TetPly(format, "uint");
    const size_t first_face = bytes.find("end_header\n") + 11 + 4 * 12;
    const bool big = format == "binary_big_endian";
    const std::uint32_t huge = 4000000000u;
    for (int k = 0; k < 4; ++k) {
      bytes[first_face + k] = static_cast<char>(huge >> (8 * (big ? 3 - k : k)));
    }
    ExpectRejected(Write("huge.ply", bytes), "PLY data ends in element 'face' row 0");
  }
  // ASCII: a face claiming 1,000,000 indices; an element claiming more rows than bytes.
  std::string ascii = TetPly("ascii");
  ascii.replace(ascii.rfind("\n3 "), 3, "\n1000000 ");
  ExpectRejected(Write("ascii_count.ply", ascii),
                 "element 'face' row 3: list count 1000000 but 3 values follow on the line");
  std::string rows = TetPly("ascii");
  rows.replace(rows.find("element face 4"), 14, "element face 4000000000");
  ExpectRejected(Write("rows.ply", rows), "4000000000 rows");
}

TEST(PlyBody, ElementAndPropertyNamesMustBeIdentifiers) {
  // tests/fuzz/crashes/mesh_ply/element_name_of_digits.ply ("element 777...777face 5"): assimp
  // 5.2 asked for ~46 GB (bad_alloc in a release build, an abort under ASan).
  const std::string src =
      std::string(TRIGRASP_SOURCE_DIR) + "/tests/fuzz/crashes/mesh_ply/element_name_of_digits.ply";
  std::ifstream in(src, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(bytes.empty());
  ExpectRejected(Write("digits.ply", bytes), "is not an identifier");
  std::string property = TetPly("ascii");
  property.replace(property.find("property float y"), 16, "property float 9y");
  ExpectRejected(Write("property.ply", property), "property name '9y' is not an identifier");
}

TEST(PlyBody, AsciiRowsAreOneLineEachWithTheDeclaredValues) {
  // tests/fuzz/crashes/mesh_ply/row_borrowing_next_line_count.ply: face row 2 "4 001 5 4" has
  // one value too few, so a token walk takes the next line's 27-digit count as its 4th value;
  // assimp, reading lines, wrapped that count and asked for 31 GB.
  const std::string src = std::string(TRIGRASP_SOURCE_DIR) +
                          "/tests/fuzz/crashes/mesh_ply/row_borrowing_next_line_count.ply";
  std::ifstream in(src, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(bytes.empty());
  ExpectRejected(Write("borrow.ply", bytes),
                 "element 'face' row 2: list count 4 but 3 values follow on the line");
  // One value too many on a vertex line; blank lines between rows are fine.
  std::string extra = TetPly("ascii");
  extra.insert(extra.find("end_header\n") + 11, "\n");
  const size_t second_row = extra.find('\n', extra.find("end_header\n") + 12);
  extra.insert(second_row, " 7");
  ExpectRejected(Write("extra.ply", extra),
                 "element 'vertex' row 0: 4 values on the line, the header declares 3");
}

TEST(PlyBody, TruncatedBodiesAreRejected) {
  std::string ascii = TetPly("ascii");
  ascii.resize(ascii.size() - 6);  // the last row "3 1 2 3\n" -> "3 "
  ExpectRejected(Write("cut.ply", ascii),
                 "element 'face' row 3: list count 3 but 0 values follow on the line");
  std::string lines = TetPly("ascii");
  lines.resize(lines.rfind("3 1 2 3"));  // the last row missing
  ExpectRejected(Write("cut_row.ply", lines), "PLY data ends in element 'face' row 3");
  std::string binary = TetPly("binary_little_endian");
  binary.resize(binary.size() - 6);
  ExpectRejected(Write("cut.ply", binary), "PLY data ends in element 'face' row 3");
}

}  // namespace
}  // namespace trigrasp::meshes
