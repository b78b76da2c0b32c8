#include "meshes/triangle_mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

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

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) Fail(path, "read error");
  return ss.str();
}

TriangleMesh FromVectors(const std::vector<double>& v, const std::vector<int>& f) {
  TriangleMesh m;
  m.vertices = Eigen::Map<const Eigen::Matrix3Xd>(v.data(), 3, static_cast<int>(v.size() / 3));
  m.triangles = Eigen::Map<const Eigen::Matrix3Xi>(f.data(), 3, static_cast<int>(f.size() / 3));
  return m;
}

// ---- OBJ: own reader keeping the file's vertex indexing (assimp would unroll face corners) ----
TriangleMesh ReadObj(const std::string& path) {
  const std::string text = ReadFile(path);
  std::vector<double> v;
  std::vector<int> f;
  std::vector<int> poly;
  size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++line_no;
    const char* s = text.c_str() + pos;
    const char* e = text.c_str() + end;
    pos = end + 1;
    while (s < e && (*s == ' ' || *s == '\t')) ++s;
    if (e - s < 2) continue;
    if (s[0] == 'v' && (s[1] == ' ' || s[1] == '\t')) {
      const char* p = s + 2;
      for (int k = 0; k < 3; ++k) {
        char* next = nullptr;
        const double x = std::strtod(p, &next);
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
        char* next = nullptr;
        const long idx = std::strtol(p, &next, 10);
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

// STL has no indexing: join corners with bit-identical coordinates (first occurrence order).
TriangleMesh JoinIdenticalCorners(const std::vector<double>& corners) {
  std::map<std::tuple<double, double, double>, int> index;
  std::vector<double> v;
  std::vector<int> f;
  for (size_t i = 0; i + 2 < corners.size(); i += 3) {
    auto key = std::make_tuple(corners[i], corners[i + 1], corners[i + 2]);
    auto [it, inserted] = index.emplace(key, static_cast<int>(v.size() / 3));
    if (inserted) {
      v.push_back(corners[i]);
      v.push_back(corners[i + 1]);
      v.push_back(corners[i + 2]);
    }
    f.push_back(it->second);
  }
  return FromVectors(v, f);
}

TriangleMesh ReadBinaryStl(const std::string& data) {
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
  return JoinIdenticalCorners(corners);
}

// Byte size of a PLY scalar type (0: unknown).
int PlyTypeSize(const std::string& type) {
  static const std::map<std::string, int> kSizes = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = kSizes.find(type);
  return it == kSizes.end() ? 0 : it->second;
}

// A PLY element or property name: a letter or '_', then letters, digits, '_', '-' or '.'.
bool IsPlyName(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) {
    return false;
  }
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) {
      return false;
    }
  }
  return true;
}

struct PlyProperty {
  bool list = false;
  std::string count_type, value_type;  // count_type only for lists
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Walks the body of a PLY with the header's layout, without interpreting values: every element
// row must be present (ASCII: one line holding exactly the declared values) and every list count
// must be an integer that the rest of the row (binary: of the file) holds.
// assimp 5.2 takes list counts as given: a 351-byte ASCII file whose face count token
// "1.444...4" it read as 74565404 took minutes and gigabytes (found by fuzz_mesh_ply,
// tests/fuzz/crashes/mesh_ply/face_count_beyond_file_size.ply).
void CheckPlyBody(const std::string& data, size_t begin, const std::string& format,
                  const std::vector<PlyElement>& elements, const std::string& path) {
  size_t pos = begin;
  const size_t left_at_start = data.size() - begin;
  std::vector<std::string_view> tokens;
  for (const PlyElement& e : elements) {
    if (e.count > 0 && e.properties.empty()) continue;  // rows without data take no bytes
    if (e.count > left_at_start) {
      Fail(path, "PLY element '" + e.name + "' has " + std::to_string(e.count) +
                     " rows, more than the file's data holds (corrupt or truncated file)");
    }
    for (std::uint64_t row = 0; row < e.count; ++row) {
      const auto truncated = [&]() {
        Fail(path, "PLY data ends in element '" + e.name + "' row " + std::to_string(row) +
                       " (truncated file?)");
      };
      const auto bad_row = [&](const std::string& what) {
        Fail(path, "PLY element '" + e.name + "' row " + std::to_string(row) + ": " + what);
      };
      if (format == "ascii") {
        // One row per line (blank lines skipped), exactly the values the layout asks for: assimp
        // reads rows line by line, so a row that borrows values from the next line would be read
        // differently by it (a 27-digit count on the next line became a 31 GB allocation).
        std::string_view line;
        do {
          if (pos >= data.size()) truncated();
          const size_t eol = std::min(data.find('\n', pos), data.size());
          line = std::string_view(data).substr(pos, eol - pos);
          pos = eol + 1;
        } while (line.find_first_not_of(" \t\r\f\v") == std::string_view::npos);
        tokens.clear();
        for (size_t i = 0; i < line.size();) {
          while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
          const size_t start = i;
          while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
          if (i > start) tokens.push_back(line.substr(start, i - start));
        }
        size_t t = 0;
        for (const PlyProperty& p : e.properties) {
          if (t >= tokens.size()) bad_row("fewer values than the header declares (truncated?)");
          const std::string_view first = tokens[t++];
          if (!p.list) continue;
          if (first.empty() || first.size() > 18 ||
              first.find_first_not_of("0123456789") != std::string_view::npos) {
            bad_row("list count '" + std::string(first.substr(0, 40)) +
                    "' is not a non-negative integer");
          }
          std::uint64_t n = 0;
          for (char c : first) n = 10 * n + static_cast<std::uint64_t>(c - '0');
          if (n > tokens.size() - t) {
            bad_row("list count " + std::to_string(n) + " but " +
                    std::to_string(tokens.size() - t) + " values follow on the line");
          }
          t += static_cast<size_t>(n);
        }
        if (t != tokens.size()) {
          bad_row(std::to_string(tokens.size()) + " values on the line, the header declares " +
                  std::to_string(t));
        }
        continue;
      }
      for (const PlyProperty& p : e.properties) {
        const bool big = format == "binary_big_endian";
        if (!p.list) {
          const size_t size = static_cast<size_t>(PlyTypeSize(p.value_type));
          if (data.size() - pos < size) truncated();
          pos += size;
          continue;
        }
        const int count_size = PlyTypeSize(p.count_type);
        if (p.count_type.find("float") != std::string::npos || p.count_type == "double") {
          Fail(path, "PLY list count type '" + p.count_type + "' is not an integer type");
        }
        if (data.size() - pos < static_cast<size_t>(count_size)) truncated();
        std::uint64_t n = 0;
        for (int k = 0; k < count_size; ++k) {
          const auto byte = static_cast<unsigned char>(data[pos + (big ? k : count_size - 1 - k)]);
          n = (n << 8) | byte;
        }
        const bool is_signed = p.count_type[0] != 'u';
        if (is_signed && count_size < 8 && (n >> (8 * count_size - 1)) != 0) {
          Fail(path,
               "PLY element '" + e.name + "' row " + std::to_string(row) + ": negative list count");
        }
        pos += static_cast<size_t>(count_size);
        const std::uint64_t value_size = static_cast<std::uint64_t>(PlyTypeSize(p.value_type));
        if (n > (data.size() - pos) / value_size) truncated();
        pos += static_cast<size_t>(n * value_size);
      }
    }
  }
}

// assimp 5.2 loops forever on a PLY header that never ends (a truncated file) or that has a line
// it does not know (e.g. "property flo$at y"); found by tests/fuzz (fuzz_mesh_ply,
// tests/fuzz/crashes/mesh_ply/). So the header is checked line by line before assimp reads it,
// and the body is walked with the header's layout (CheckPlyBody).
void CheckPlyHeader(const std::string& data, const std::string& path) {
  std::istringstream in(data);
  std::string line;
  int number = 0;
  std::string format;
  std::vector<PlyElement> elements;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::vector<std::string> w{std::istream_iterator<std::string>(words),
                               std::istream_iterator<std::string>()};
    const auto bad = [&](const std::string& what) {
      Fail(path, "PLY header line " + std::to_string(number) + ": " + what);
    };
    if (number == 1) {
      if (w.size() != 1 || w[0] != "ply") bad("expected 'ply'");
      continue;
    }
    if (w.empty()) bad("empty line");
    if (w[0] == "end_header" && w.size() == 1) {
      if (format.empty()) bad("end_header before the format line");
      const std::streamoff body = in.tellg();
      CheckPlyBody(data, body < 0 ? data.size() : static_cast<size_t>(body), format, elements,
                   path);
      return;
    }
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3 ||
          (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian")) {
        bad("bad format line");
      }
      format = w[1];
    } else if (w[0] == "element") {
      if (w.size() != 3 || w[2].empty() || w[2].size() > 18 ||
          w[2].find_first_not_of("0123456789") != std::string::npos) {
        bad("expected 'element NAME COUNT'");
      }
      // assimp 5.2 tries to allocate ~46 GB for "element 777...777face 5" (fuzz_mesh_ply,
      // tests/fuzz/crashes/mesh_ply/element_name_of_digits.ply): names must be identifiers.
      if (!IsPlyName(w[1])) bad("element name '" + w[1].substr(0, 40) + "' is not an identifier");
      elements.push_back({w[1], std::stoull(w[2]), {}});
    } else if (w[0] == "property") {
      const bool list =
          w.size() == 5 && w[1] == "list" && PlyTypeSize(w[2]) > 0 && PlyTypeSize(w[3]) > 0;
      if (!list && !(w.size() == 3 && PlyTypeSize(w[1]) > 0)) bad("bad property line");
      if (!IsPlyName(w.back()))
        bad("property name '" + w.back().substr(0, 40) + "' is not an identifier");
      if (elements.empty()) bad("property before any element");
      PlyProperty p;
      p.list = list;
      p.count_type = list ? w[2] : "";
      p.value_type = list ? w[3] : w[1];
      elements.back().properties.push_back(p);
    } else {
      bad("unknown keyword '" + w[0] + "'");
    }
  }
  Fail(path, "PLY header has no end_header line (truncated file?)");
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
  if (join_corners) return JoinIdenticalCorners(corners);
  return FromVectors(v, f);
}

}  // namespace

void ValidateMesh(const TriangleMesh& mesh, const std::string& what) {
  if (mesh.num_triangles() == 0) throw std::invalid_argument(what + ": mesh has no triangles");
  if (!mesh.vertices.allFinite()) {
    throw std::invalid_argument(what + ": mesh has NaN or infinite vertex coordinates");
  }
  if (mesh.triangles.minCoeff() < 0 || mesh.triangles.maxCoeff() >= mesh.num_vertices()) {
    throw std::invalid_argument(what + ": triangle index out of range");
  }
}

int DropDegenerateTriangles(TriangleMesh* mesh) {
  int kept = 0;
  const int n = mesh->num_triangles();
  for (int t = 0; t < n; ++t) {
    const Eigen::Vector3i tri = mesh->triangles.col(t);
    bool degenerate = tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0];
    if (!degenerate) {
      const Eigen::Vector3d a = mesh->vertices.col(tri[0]), b = mesh->vertices.col(tri[1]),
                            c = mesh->vertices.col(tri[2]);
      const double longest =
          std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
      degenerate = !((b - a).cross(c - a).norm() > 1e-12 * longest);
    }
    if (!degenerate) mesh->triangles.col(kept++) = tri;
  }
  mesh->triangles.conservativeResize(3, kept);
  return n - kept;
}

TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options,
                      MeshLoadReport* report) {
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
    mesh = IsBinaryStl(data) ? ReadBinaryStl(data) : ReadWithAssimp(path, true);
  } else if (ext == "ply") {
    CheckPlyHeader(ReadFile(path), path);
    mesh = ReadWithAssimp(path, false);
  } else {
    Fail(path, "unsupported format '." + ext + "' (use .obj, .stl or .ply)");
  }
  if (!mesh.vertices.allFinite()) Fail(path, "NaN or infinite vertex coordinates");
  if (mesh.num_triangles() == 0) Fail(path, "no triangles");
  // Topology is judged on the file's triangles: dropping a zero-area triangle with three distinct
  // indices would open an edge of an otherwise closed surface (it encloses no volume).
  MeshLoadReport analysis;
  if (report != nullptr) analysis = AnalyzeMesh(mesh);
  const int dropped = DropDegenerateTriangles(&mesh);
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
  return mesh;
}

Eigen::AlignedBox3d MeshBounds(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (int i = 0; i < mesh.num_vertices(); ++i) box.extend(mesh.vertices.col(i));
  return box;
}

void AppendMesh(const TriangleMesh& b, TriangleMesh* a) {
  const int nv = a->num_vertices(), nt = a->num_triangles();
  a->vertices.conservativeResize(3, nv + b.num_vertices());
  a->vertices.rightCols(b.num_vertices()) = b.vertices;
  a->triangles.conservativeResize(3, nt + b.num_triangles());
  a->triangles.rightCols(b.num_triangles()) = b.triangles.array() + nv;
}

TriangleMesh TransformMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X_AB) {
  TriangleMesh out = mesh;
  out.vertices = (X_AB.linear() * mesh.vertices).colwise() + X_AB.translation();
  return out;
}

MeshMassProperties ComputeMassProperties(const TriangleMesh& mesh, bool solid) {
  MeshMassProperties mp;
  // Integrals of 1, x, y, z, x^2, y^2, z^2, xy, yz, zx over the solid (Eberly, "Polyhedral
  // Mass Properties", via the divergence theorem) — relative to a reference point near the mesh
  // to limit round-off.
  const Eigen::Vector3d ref =
      mesh.num_vertices() > 0 ? Eigen::Vector3d(mesh.vertices.col(0)) : Eigen::Vector3d::Zero();
  double intg[10] = {0};
  Eigen::Vector3d area_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d area_second = Eigen::Matrix3d::Zero();
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3d p0 = mesh.vertices.col(mesh.triangles(0, t)) - ref;
    const Eigen::Vector3d p1 = mesh.vertices.col(mesh.triangles(1, t)) - ref;
    const Eigen::Vector3d p2 = mesh.vertices.col(mesh.triangles(2, t)) - ref;
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    const double area = 0.5 * n.norm();
    mp.area += area;
    area_moment += area * (p0 + p1 + p2) / 3.0;
    // Exact surface second moment of a triangle: A/12 (sum p_i p_i^T + (sum p_i)(sum p_i)^T).
    const Eigen::Vector3d s = p0 + p1 + p2;
    area_second +=
        area / 12.0 *
        (p0 * p0.transpose() + p1 * p1.transpose() + p2 * p2.transpose() + s * s.transpose());
    Eigen::Vector3d f1, f2, f3, g0, g1, g2;
    for (int k = 0; k < 3; ++k) {
      const double w0 = p0[k], w1 = p1[k], w2 = p2[k];
      const double t0 = w0 + w1, t1 = w0 * w0, t2 = t1 + w1 * t0;
      f1[k] = t0 + w2;
      f2[k] = t2 + w2 * f1[k];
      f3[k] = w0 * t1 + w1 * t2 + w2 * f2[k];
      g0[k] = f2[k] + w0 * (f1[k] + w0);
      g1[k] = f2[k] + w1 * (f1[k] + w1);
      g2[k] = f2[k] + w2 * (f1[k] + w2);
    }
    intg[0] += n.x() * f1.x();
    intg[1] += n.x() * f2.x();
    intg[2] += n.y() * f2.y();
    intg[3] += n.z() * f2.z();
    intg[4] += n.x() * f3.x();
    intg[5] += n.y() * f3.y();
    intg[6] += n.z() * f3.z();
    intg[7] += n.x() * (p0.y() * g0.x() + p1.y() * g1.x() + p2.y() * g2.x());
    intg[8] += n.y() * (p0.z() * g0.y() + p1.z() * g1.y() + p2.z() * g2.y());
    intg[9] += n.z() * (p0.x() * g0.z() + p1.x() * g1.z() + p2.x() * g2.z());
  }
  const double mult[10] = {1. / 6,  1. / 24, 1. / 24,  1. / 24,  1. / 60,
                           1. / 60, 1. / 60, 1. / 120, 1. / 120, 1. / 120};
  for (int i = 0; i < 10; ++i) intg[i] *= mult[i];
  mp.volume = intg[0];
  if (mp.area > 0) mp.surface_centroid = ref + area_moment / mp.area;
  if (mp.volume != 0) {
    const Eigen::Vector3d c(intg[1] / mp.volume, intg[2] / mp.volume, intg[3] / mp.volume);
    mp.volume_centroid = ref + c;
    if (solid) {
      Eigen::Matrix3d I;
      I(0, 0) = intg[5] + intg[6] - mp.volume * (c.y() * c.y() + c.z() * c.z());
      I(1, 1) = intg[4] + intg[6] - mp.volume * (c.z() * c.z() + c.x() * c.x());
      I(2, 2) = intg[4] + intg[5] - mp.volume * (c.x() * c.x() + c.y() * c.y());
      I(0, 1) = I(1, 0) = -(intg[7] - mp.volume * c.x() * c.y());
      I(1, 2) = I(2, 1) = -(intg[8] - mp.volume * c.y() * c.z());
      I(0, 2) = I(2, 0) = -(intg[9] - mp.volume * c.z() * c.x());
      mp.inertia = I;
    }
  }
  if (!solid && mp.area > 0) {
    // Surface "inertia" about the surface centroid: tr(S) 1 - S with S the second moment.
    const Eigen::Vector3d c = area_moment / mp.area;
    const Eigen::Matrix3d S = area_second - mp.area * c * c.transpose();
    mp.inertia = S.trace() * Eigen::Matrix3d::Identity() - S;
  }
  return mp;
}

}  // namespace trigrasp::meshes
