#include "benchmarks/record/record.h"

#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "dataset/git_commit.h"

namespace trigrasp::benchmarks {
namespace {

std::string FirstLine(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (key.empty() || line.rfind(key, 0) == 0) {
      const size_t colon = line.find(':');
      return key.empty() || colon == std::string::npos ? line : line.substr(colon + 2);
    }
  }
  return "unknown";
}

}  // namespace

std::string RecordHeader(const std::string& title, int argc, char** argv) {
  std::ostringstream s;
  s << "# " << title << "\n\n";
  s << "- command: `";
  for (int i = 0; i < argc; ++i) s << (i ? " " : "") << argv[i];
  s << "`\n";
  const std::string commit = TRIGRASP_GIT_COMMIT;
  s << "- commit: " << (commit.empty() ? "unknown" : commit) << "\n";
  s << "- machine: " << FirstLine("/proc/cpuinfo", "model name") << ", "
    << std::thread::hardware_concurrency() << " hardware threads\n";
  // /proc/loadavg: the three averages, then runnable/total tasks and the last PID.
  std::istringstream load(FirstLine("/proc/loadavg", ""));
  std::string l1, l5, l15;
  load >> l1 >> l5 >> l15;
  s << "- load average (1, 5, 15 min) at the start: " << l1 << " " << l5 << " " << l15 << "\n";
  char when[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(when, sizeof(when), "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  s << "- run at: " << when << "\n\n";
  return s.str();
}

void WriteRecord(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path);
  }
}

}  // namespace trigrasp::benchmarks
