// Mesh files: LoadMesh (OBJ, STL, PLY) and LoadMeshVertices.
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "meshes/internal/large_buffer.h"
#include "meshes/internal/mesh_index.h"
#include "meshes/internal/ply_check.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Extension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return Lower(path.substr(dot + 1));
}

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("mesh '" + path + "': " + what);
}

// The file's bytes into a Buffer (std::string, or a large buffer that is not zeroed before being
// read into: a scan's OBJ runs to 100 MB), followed by `extra` NUL bytes.
template <typename Buffer>
Buffer ReadBytes(const std::string& path, size_t extra) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) Fail(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  const std::streamoff size = std::max<std::streamoff>(in.tellg(), 0);
  Buffer data;
  data.resize(static_cast<size_t>(size) + extra);
  size_t read = 0;
  if (size > 0) {
    in.seekg(0);
    in.read(data.data(), size);
    read = static_cast<size_t>(in.gcount());
  }
  if (in.bad()) Fail(path, "read error");
  data.resize(read + extra);
  std::fill(data.begin() + static_cast<std::ptrdiff_t>(read), data.end(), '\0');
  return data;
}

std::string ReadFile(const std::string& path) { return ReadBytes<std::string>(path, 0); }

// With a terminating NUL, so number parsing cannot run past the end.
internal::LargeVector<char> ReadTextFile(const std::string& path) {
  return ReadBytes<internal::LargeVector<char>>(path, 1);
}

TriangleMesh FromVectors(const std::vector<double>& v, const std::vector<int>& f) {
  TriangleMesh m;
  m.vertices = Eigen::Map<const Eigen::Matrix3Xd>(v.data(), 3, static_cast<int>(v.size() / 3));
  m.triangles = Eigen::Map<const Eigen::Matrix3Xi>(f.data(), 3, static_cast<int>(f.size() / 3));
  return m;
}

bool IsSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// strtod(p, next) for a number starting at or after p (within the line [p, e)): std::from_chars
// (correctly rounded like strtod, several times faster), and strtod itself for what from_chars
// reads differently or not at all (a leading '+', hexadecimal "0x...", out-of-range values, no
// number) or when only whitespace is left on the line (strtod goes on to the next line). Same
// value, same end.
double ParseDouble(const char* p, const char* e, const char* end_of_text, const char** next) {
  const char* q = p;
  while (q < e && IsSpace(*q)) ++q;
  if (q < e && *q != '+') {
    double x = 0;
    const auto [ptr, ec] = std::from_chars(q, end_of_text, x);
    if (ec == std::errc() && !(ptr < end_of_text && (*ptr == 'x' || *ptr == 'X'))) {
      *next = ptr;
      return x;
    }
  }
  char* n = nullptr;
  const double x = std::strtod(p, &n);
  *next = n;
  return x;
}

// strtol(p, next, 10): plain decimal integers of up to 18 digits directly, anything else
// (leading whitespace or '+', longer numbers) through strtol itself.
long ParseLong(const char* p, const char** next) {
  const char* q = p;
  const bool negative = *q == '-';
  if (negative) ++q;
  const char* digits = q;
  long value = 0;
  while (*q >= '0' && *q <= '9' && q - digits < 18) value = 10 * value + (*q++ - '0');
  if (q > digits && !(*q >= '0' && *q <= '9')) {
    *next = q;
    return negative ? -value : value;
  }
  char* n = nullptr;
  const long x = std::strtol(p, &n, 10);
  *next = n;
  return x;
}

// Lines whose first non-blank characters are `c` and a blank (an upper bound for reserving).
size_t CountLinesStartingWith(std::string_view text, char c) {
  size_t n = 0;
  for (size_t pos = 0; pos < text.size();) {
    size_t s = pos;
    while (s < text.size() && (text[s] == ' ' || text[s] == '\t')) ++s;
    if (s + 1 < text.size() && text[s] == c && (text[s + 1] == ' ' || text[s + 1] == '\t')) ++n;
    const void* nl = std::memchr(text.data() + s, '\n', text.size() - s);
    if (nl == nullptr) break;
    pos = static_cast<const char*>(nl) - text.data() + 1;
  }
  return n;
}

// ---- OBJ: own reader keeping the file's vertex indexing (assimp would unroll face corners) ----
TriangleMesh ReadObj(const std::string& path) {
  const internal::LargeVector<char> buffer = ReadTextFile(path);
  const std::string_view text(buffer.data(), buffer.size() - 1);  // NUL-terminated
  std::vector<double> v;
  std::vector<int> f;
  v.reserve(3 * CountLinesStartingWith(text, 'v'));
  f.reserve(3 * CountLinesStartingWith(text, 'f'));
  std::vector<int> poly;
  const char* const end_of_text = text.data() + text.size();
  size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const void* nl = std::memchr(text.data() + pos, '\n', text.size() - pos);
    const size_t end = nl == nullptr ? text.size() : static_cast<const char*>(nl) - text.data();
    ++line_no;
    const char* s = text.data() + pos;
    const char* e = text.data() + end;
    pos = end + 1;
    while (s < e && (*s == ' ' || *s == '\t')) ++s;
    if (e - s < 2) continue;
    if (s[0] == 'v' && (s[1] == ' ' || s[1] == '\t')) {
      const char* p = s + 2;
      for (int k = 0; k < 3; ++k) {
        const char* next = nullptr;
        const double x = ParseDouble(p, e, end_of_text, &next);
        if (next == p || next > e) {
          Fail(path, "line " + std::to_string(line_no) + ": vertex needs 3 numbers");
        }
        v.push_back(x);
        p = next;
      }
    } else if (s[0] == 'f' && (s[1] == ' ' || s[1] == '\t')) {
      poly.clear();
      const char* p = s + 2;
      while (p < e) {
        while (p < e && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
        if (p >= e) break;
        const char* next = nullptr;
        const long idx = ParseLong(p, &next);
        if (next == p) Fail(path, "line " + std::to_string(line_no) + ": bad face index");
        const long nv = static_cast<long>(v.size() / 3);
        const long resolved = idx > 0 ? idx - 1 : nv + idx;  // negative = relative
        if (idx == 0 || resolved < 0 || resolved >= nv) {
          Fail(path, "line " + std::to_string(line_no) + ": face index " + std::to_string(idx) +
                         " out of range (" + std::to_string(nv) + " vertices so far)");
        }
        poly.push_back(static_cast<int>(resolved));
        p = next;
        while (p < e && *p != ' ' && *p != '\t' && *p != '\r') ++p;  // skip /vt/vn
      }
      if (poly.size() < 3)
        Fail(path, "line " + std::to_string(line_no) + ": face needs 3 vertices");
      for (size_t k = 1; k + 1 < poly.size(); ++k) {  // fan triangulation
        f.push_back(poly[0]);
        f.push_back(poly[k]);
        f.push_back(poly[k + 1]);
      }
    }
  }
  return FromVectors(v, f);
}

// ---- binary STL: own reader (assimp takes a binary file whose header says "solid" for ASCII) ----
bool IsBinaryStl(const std::string& data) {
  if (data.size() < 84) return false;
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  return data.size() == 84 + 50 * static_cast<std::uint64_t>(n);
}

// STL has no indexing: join corners with identical coordinates (compared as numbers, so -0 and 0
// join), numbered in order of first occurrence; the first occurrence's coordinates are kept.
// Open-addressing hash table over the corners (the caller has checked they are finite).
TriangleMesh JoinIdenticalCorners(const std::vector<double>& corners) {
  const size_t n = corners.size() / 3;
  size_t capacity = 16;
  while (capacity < 2 * n) capacity *= 2;
  std::vector<int> table(capacity, -1);  // vertex id
  std::vector<double> v;
  v.reserve(corners.size());
  std::vector<int> f(n);
  auto bits = [](double x) {
    x += 0.0;  // -0 -> +0
    std::uint64_t b = 0;
    std::memcpy(&b, &x, sizeof b);
    return b;
  };
  for (size_t i = 0; i < n; ++i) {
    const double* c = &corners[3 * i];
    std::uint64_t h = bits(c[0]) * 0x9E3779B97F4A7C15ull;
    h = (h ^ (h >> 29) ^ bits(c[1])) * 0xBF58476D1CE4E5B9ull;
    h = (h ^ (h >> 31) ^ bits(c[2])) * 0x94D049BB133111EBull;
    size_t slot = (h ^ (h >> 32)) & (capacity - 1);
    for (;; slot = (slot + 1) & (capacity - 1)) {
      const int id = table[slot];
      if (id < 0) {
        table[slot] = static_cast<int>(v.size() / 3);
        f[i] = table[slot];
        v.insert(v.end(), c, c + 3);
        break;
      }
      const double* o = &v[3 * static_cast<size_t>(id)];
      if (o[0] == c[0] && o[1] == c[1] && o[2] == c[2]) {
        f[i] = id;
        break;
      }
    }
  }
  return FromVectors(v, f);
}

// Fails naming the file when a coordinate is NaN or infinite (as LoadMesh does after reading).
void CheckFinite(const std::vector<double>& coordinates, const std::string& path) {
  for (const double x : coordinates) {
    if (!std::isfinite(x)) Fail(path, "NaN or infinite vertex coordinates");
  }
}

// Facet corners of a binary STL, 9 coordinates per facet (its stored normal is skipped).
std::vector<double> BinaryStlCorners(const std::string& data) {
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  std::vector<double> corners;
  corners.reserve(9 * static_cast<size_t>(n));
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = data.data() + 84 + 50 * static_cast<size_t>(t) + 12;  // skip the normal
    for (int k = 0; k < 9; ++k) {
      float x = 0;
      std::memcpy(&x, rec + 4 * k, 4);
      corners.push_back(static_cast<double>(x));
    }
  }
  return corners;
}

// ---- assimp (ASCII STL, PLY) without vertex joining ----
TriangleMesh ReadWithAssimp(const std::string& path, bool join_corners) {
  Assimp::Importer importer;
  // No post-processing, so no JoinIdenticalVertices (file indexing kept) and no Triangulate:
  // Debian's assimp 5.2 has ai_assert enabled, and aiProcess_Triangulate aborts the process on a
  // PLY whose face data is truncated (TriangulateProcess.cpp:238; found by tests/fuzz,
  // tests/fuzz/crashes/mesh_ply/). Polygons are fan-triangulated below, points and lines skipped.
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr) Fail(path, std::string("cannot parse: ") + importer.GetErrorString());
  // Every face index takes at least one byte of the file, so more indices than bytes means a
  // corrupt count (CheckPlyBody already rejects those for PLY; this guards the fan below).
  std::error_code size_error;
  const std::uintmax_t file_bytes = std::filesystem::file_size(path, size_error);
  std::uintmax_t indices = 0;
  std::vector<double> v;
  std::vector<int> f;
  std::vector<double> corners;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const int base = static_cast<int>(v.size() / 3);
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      v.push_back(mesh->mVertices[i].x);
      v.push_back(mesh->mVertices[i].y);
      v.push_back(mesh->mVertices[i].z);
    }
    for (unsigned i = 0; i < mesh->mNumFaces; ++i) {
      const aiFace& face = mesh->mFaces[i];
      if (face.mNumIndices < 3 || face.mIndices == nullptr) continue;  // point, line, empty
      indices += face.mNumIndices;
      if (!size_error && indices > file_bytes) {
        Fail(path, "face " + std::to_string(i) + " has " + std::to_string(face.mNumIndices) +
                       " indices, more than the file's " + std::to_string(file_bytes) +
                       " bytes hold (corrupt face data)");
      }
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) Fail(path, "face index out of range");
      }
      for (unsigned t = 1; t + 1 < face.mNumIndices; ++t) {  // fan (0, t, t + 1)
        for (const unsigned idx : {face.mIndices[0], face.mIndices[t], face.mIndices[t + 1]}) {
          f.push_back(base + static_cast<int>(idx));
          if (join_corners) {
            corners.push_back(mesh->mVertices[idx].x);
            corners.push_back(mesh->mVertices[idx].y);
            corners.push_back(mesh->mVertices[idx].z);
          }
        }
      }
    }
  }
  if (join_corners) {
    CheckFinite(corners, path);
    return JoinIdenticalCorners(corners);
  }
  return FromVectors(v, f);
}

}  // namespace

TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options,
                      MeshLoadReport* report) {
  return internal::LoadMesh(path, options, report, nullptr);
}

TriangleMesh internal::LoadMesh(const std::string& path, const MeshLoadOptions& options,
                                MeshLoadReport* report, std::unique_ptr<MeshIndex>* index) {
  if (index != nullptr) index->reset();
  if (!(options.scale == 0 || (std::isfinite(options.scale) && options.scale > 0))) {
    Fail(path,
         "scale must be finite and > 0 (or 0 for none), got " + std::to_string(options.scale));
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) Fail(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  }
  const std::string ext = Extension(path);
  TriangleMesh mesh;
  if (ext == "obj") {
    mesh = ReadObj(path);
  } else if (ext == "stl") {
    const std::string data = ReadFile(path);
    if (IsBinaryStl(data)) {
      const std::vector<double> corners = BinaryStlCorners(data);
      CheckFinite(corners, path);
      mesh = JoinIdenticalCorners(corners);
    } else {
      mesh = ReadWithAssimp(path, true);
    }
  } else if (ext == "ply") {
    internal::CheckPly(ReadFile(path), path);
    mesh = ReadWithAssimp(path, false);
  } else {
    Fail(path, "unsupported format '." + ext + "' (use .obj, .stl or .ply)");
  }
  if (!mesh.vertices.allFinite()) Fail(path, "NaN or infinite vertex coordinates");
  if (mesh.num_triangles() == 0) Fail(path, "no triangles");
  // Topology is judged on the file's triangles: dropping a zero-area triangle with three distinct
  // indices would open an edge of an otherwise closed surface (it encloses no volume).
  MeshLoadReport analysis;
  std::unique_ptr<MeshIndex> kept;
  if (report != nullptr) {
    if (index != nullptr) kept = std::make_unique<MeshIndex>();
    analysis = AnalyzeMesh(mesh, kept.get());
  }
  const int dropped = DropDegenerateTriangles(&mesh);
  // The kept structures describe the analysed triangles at the file's scale.
  if (dropped > 0 || options.scale > 0) kept.reset();
  if (mesh.num_triangles() == 0) {
    Fail(path, "no triangles (all " + std::to_string(dropped) + " are degenerate)");
  }
  if (options.scale > 0) {
    mesh.vertices *= options.scale;
  } else {
    const Eigen::AlignedBox3d box = MeshBounds(mesh);
    const double diagonal = box.diagonal().norm();
    const double extent = box.sizes().maxCoeff();
    if (diagonal > kMaxDiagonal) {
      Fail(path, "bounding box diagonal " + std::to_string(diagonal) + " m exceeds " +
                     std::to_string(kMaxDiagonal) + " m: not metres? give a scale (--scale)");
    }
    if (extent < kMinExtent) {
      Fail(path, "largest extent " + std::to_string(extent) + " m is under " +
                     std::to_string(kMinExtent) + " m: not metres? give a scale (--scale)");
    }
  }
  if (report != nullptr) {
    *report = std::move(analysis);
    report->degenerate_dropped = dropped;
    if (dropped > 0) {
      report->warnings.insert(report->warnings.begin(),
                              std::to_string(dropped) + " degenerate triangles dropped");
    }
  }
  if (index != nullptr) *index = std::move(kept);
  return mesh;
}

Eigen::Matrix3Xd LoadMeshVertices(const std::string& path) {
  const std::string data = ReadFile(path);
  Eigen::Matrix3Xd v;
  if (IsBinaryStl(data) && data.size() > 84) {
    const std::vector<double> corners = BinaryStlCorners(data);
    v = Eigen::Map<const Eigen::Matrix3Xd>(corners.data(), 3,
                                           static_cast<Eigen::Index>(corners.size() / 3));
  } else {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
    if (scene == nullptr || scene->mRootNode == nullptr) {
      Fail(path, std::string("cannot parse: ") + importer.GetErrorString());
    }
    // Node transforms are applied (COLLADA files may place meshes under transformed nodes).
    std::vector<Eigen::Vector3d> pts;
    std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack = {{scene->mRootNode, aiMatrix4x4()}};
    while (!stack.empty()) {
      auto [node, parent] = stack.back();
      stack.pop_back();
      const aiMatrix4x4 M = parent * node->mTransformation;
      for (unsigned i = 0; i < node->mNumMeshes; ++i) {
        const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
        for (unsigned k = 0; k < mesh->mNumVertices; ++k) {
          const aiVector3D p = M * mesh->mVertices[k];
          pts.emplace_back(p.x, p.y, p.z);
        }
      }
      for (unsigned c = 0; c < node->mNumChildren; ++c) stack.push_back({node->mChildren[c], M});
    }
    v.resize(3, static_cast<Eigen::Index>(pts.size()));
    for (size_t i = 0; i < pts.size(); ++i) v.col(i) = pts[i];
  }
  if (v.cols() == 0) Fail(path, "no vertices");
  if (!v.allFinite()) Fail(path, "NaN or infinite vertex coordinates");
  return v;
}

}  // namespace trigrasp::meshes
