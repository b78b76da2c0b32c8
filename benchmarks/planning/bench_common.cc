#include "benchmarks/planning/bench_common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <thread>

#include "meshes/object_model.h"

namespace trigrasp::benchmarks {

namespace fs = std::filesystem;

std::vector<ObjectCase> TrainingObjects() {
  std::vector<ObjectCase> v;
  for (const char* s : {"box:0.06,0.04,0.2", "box:0.05,0.05,0.05", "box:0.08,0.06,0.12"}) {
    v.push_back({s, s, "box"});
  }
  for (const char* s : {"sphere:0.03", "sphere:0.04", "sphere:0.05"}) v.push_back({s, s, "sphere"});
  for (const char* s : {"cylinder:0.025,0.1", "cylinder:0.03,0.12", "cylinder:0.04,0.15"}) {
    v.push_back({s, s, "cylinder"});
  }
  for (const char* s : {"cone:0.04,0.01,0.15", "cone:0.05,0.02,0.1"}) v.push_back({s, s, "cone"});
  v.push_back({"cup", "cup", "procedural"});
  v.push_back({"flask", "flask", "procedural"});
  std::vector<std::string> ycb;
  for (const auto& e : fs::directory_iterator(meshes::BundledYcbFolder())) {
    if (e.path().extension() == ".obj") ycb.push_back(e.path().string());
  }
  std::sort(ycb.begin(), ycb.end());
  for (const std::string& p : ycb) v.push_back({p, fs::path(p).stem().string(), "ycb"});
  return v;
}

double Percentile(std::vector<double> v, double p) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx));
  const size_t hi = static_cast<size_t>(std::ceil(idx));
  if (std::isinf(v[lo]) || std::isinf(v[hi]) || lo == hi) return lo == hi ? v[lo] : v[hi];
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

meshes::ObjectModel LoadObjectForPlanning(const std::string& source) {
  meshes::ObjectModel object = meshes::LoadObject(source);
  object.ray_caster();
  object.distance_field();
  return object;
}

double Median(std::vector<double> v) { return Percentile(std::move(v), 0.5); }

std::string Num(double x, int precision) {
  if (std::isnan(x)) return "";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << std::setprecision(precision) << x;
  return s.str();
}

std::string LoadAverage() {
  std::ifstream f("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  if (!(f >> a >> b >> c)) return "";
  std::ostringstream s;
  s << "load average " << a << " " << b << " " << c;
  return s.str();
}

namespace {

std::string Commit() {
  const std::string cmd = "git -C '" + std::string(TRIGRASP_SOURCE_DIR) +
                          "' describe --always --dirty --abbrev=12 2>/dev/null";
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[128];
    while (fgets(buf, sizeof(buf), p) != nullptr) out += buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

std::string CpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown CPU";
}

}  // namespace

std::string RunHeader(int argc, char** argv) {
  std::ostringstream s;
  s << "- command: `";
  for (int i = 0; i < argc; ++i) s << (i ? " " : "") << argv[i];
  s << "`\n- commit: " << Commit() << "\n- machine: " << CpuModel() << ", "
    << std::thread::hardware_concurrency() << " hardware threads\n";
  const std::time_t now = std::time(nullptr);
  char when[64];
  std::strftime(when, sizeof(when), "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  s << "- started: " << when << ", " << LoadAverage() << "\n";
  return s.str();
}

}  // namespace trigrasp::benchmarks
