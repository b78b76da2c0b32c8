// Prints the README table: every bundled YCB scan, its class in meshes/data/SOURCES.md, the
// fitted virtual primitive and every candidate's fit_score.
// Run: build/benchmarks/meshes/meshes_fit_table   (no arguments; also accepts object names)
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "meshes/object_model.h"
#include "meshes/primitive_fit.h"

using trigrasp::meshes::FitResult;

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
  for (int i = 1; i < argc; ++i) names.push_back(argv[i]);
  if (names.empty()) {
    for (const auto& e : fs::directory_iterator(m::BundledYcbFolder()))
      if (e.path().extension() == ".obj") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
  }
  std::printf("| object | SOURCES.md class | fitted | dimensions (m) | fit_score | box | sphere | cylinder | cone |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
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
    std::printf("| %s | %s | **%s** | %s | %.3f |", name.c_str(),
                classes.count(name) ? classes[name].c_str() : "-",
                m::PrimitiveName(r.best.shape).c_str(), dims.c_str(), r.fit_score);
    for (const auto& c : r.candidates) std::printf(" %.3f |", c.fit_score);
    std::printf("\n");
  }
  return 0;
}
