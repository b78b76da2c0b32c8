#include "meshes/internal/ply_check.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace trigrasp::meshes::internal {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("mesh '" + path + "': " + what);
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
}  // namespace

void CheckPly(const std::string& data, const std::string& path) {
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

}  // namespace trigrasp::meshes::internal
