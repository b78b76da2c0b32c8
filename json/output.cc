#include "json/output.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace trigrasp::json {

nlohmann::json JsonNumber(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

std::string Dump(const nlohmann::json& j) { return j.dump(2); }

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) {
      throw std::invalid_argument("cannot write '" + path + "': " + std::strerror(errno));
    }
    bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() &&
              std::fputc('\n', f) != EOF && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) {
      std::remove(tmp.c_str());
      throw std::invalid_argument("cannot write '" + path + "': write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw std::invalid_argument("cannot write '" + path + "': " + std::strerror(err));
  }
}

}  // namespace trigrasp::json
