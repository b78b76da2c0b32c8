// The fit table: every bundled YCB scan, its class in meshes/data/SOURCES.md, the fitted virtual
// primitive and every candidate's fit_score (the same result as `trigrasp fit NAME`).
// Run: build/benchmarks/meshes/meshes_fit_table [--record FILE.md] [NAME ...]
//   prints the Markdown table, or with --record writes it with how it was made (the recorded
//   one is benchmarks/results/fit_table.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "benchmarks/record/record.h"
#include "meshes/object_model.h"
#include "meshes/primitive_fit.h"

using trigrasp::meshes::FitResult;

namespace {

// printf into a string.
template <typename... Args>
void Append(std::string* out, const char* fmt, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  *out += buf;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  namespace m = trigrasp::meshes;
  std::map<std::string, std::string> classes;
  std::ifstream in(std::string(TRIGRASP_SOURCE_DIR) + "/meshes/data/SOURCES.md");
  const std::regex row(R"(^\| `ycb/([0-9a-z_]+)\.obj` \| ([^|]+) \|)");
  std::string line;
  while (std::getline(in, line)) {
    std::smatch s;
    if (std::regex_search(line, s, row)) classes[s[1]] = s[2];
  }
  std::vector<std::string> names;
  std::string record;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--record" && i + 1 < argc) {
      record = argv[++i];
    } else {
      names.push_back(argv[i]);
    }
  }
  if (names.empty()) {
    for (const auto& e : fs::directory_iterator(m::BundledYcbFolder()))
      if (e.path().extension() == ".obj") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
  }
  std::string table;
  Append(&table,
         "| object | SOURCES.md class | fitted | dimensions (m) | fit_score | box | sphere | "
         "cylinder | cone |\n");
  Append(&table, "|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& name : names) {
    const m::ObjectModel o = m::LoadObject(name);
    const FitResult r = m::FitPrimitive(o);
    std::string spec = m::PrimitiveSpec(r.best.shape);
    spec = spec.substr(spec.find(':') + 1);
    // Shorten to millimetre precision for the table.
    std::string dims;
    size_t pos = 0;
    while (pos < spec.size()) {
      size_t comma = spec.find(',', pos);
      if (comma == std::string::npos) comma = spec.size();
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3f", std::stod(spec.substr(pos, comma - pos)));
      dims += (dims.empty() ? "" : ", ") + std::string(buf);
      pos = comma + 1;
    }
    Append(&table, "| %s | %s | **%s** | %s | %.3f |", name.c_str(),
           classes.count(name) ? classes[name].c_str() : "-",
           m::PrimitiveName(r.best.shape).c_str(), dims.c_str(), r.fit_score);
    for (const auto& c : r.candidates) Append(&table, " %.3f |", c.fit_score);
    Append(&table, "\n");
  }
  if (record.empty()) {
    std::fputs(table.c_str(), stdout);
    return 0;
  }
  trigrasp::benchmarks::WriteRecord(
      record,
      trigrasp::benchmarks::RecordHeader("Virtual-primitive fit of every bundled YCB scan", argc,
                                         argv) +
          "Dimensions: box size x, y, z; sphere radius; cylinder radius, height; cone bottom "
          "radius, top radius, height. fit_score = (V_hull / V_primitive) exp(-rms / rho_P); the "
          "simplest class (sphere < cylinder < box < cone) within 0.03 of the best is chosen, a "
          "frustum only when it tapers by >= 20 %. Columns box ... cone: each candidate's "
          "fit_score.\n\n" +
          table);
  return 0;
}
