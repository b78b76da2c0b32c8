#include "meshes/data_directory.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#ifndef TRIGRASP_INSTALL_DATADIR
#error "TRIGRASP_INSTALL_DATADIR must be defined by the build"
#endif

namespace trigrasp::meshes {
namespace {

namespace fs = std::filesystem;

bool IsDataFolder(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "kinematics" / "hands", ec);
}

// Folders of the binary holding this function (dladdr: the executable, or the shared object
// such as the Python module that links the library statically) and of the running executable.
std::vector<fs::path> BinaryFolders() {
  std::vector<fs::path> out;
  std::error_code ec;
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&DataDirectory), &info) != 0 && info.dli_fname != nullptr &&
      info.dli_fname[0] != '\0') {
    const fs::path p = fs::canonical(info.dli_fname, ec);
    if (!ec) out.push_back(p.parent_path());
  }
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec) out.push_back(exe.parent_path());
  return out;
}

}  // namespace

std::string DataDirectory() {
  if (const char* env = std::getenv("TRIGRASP_DATA_DIR"); env != nullptr && env[0] != '\0') {
    if (!IsDataFolder(env)) {
      throw std::invalid_argument(std::string("TRIGRASP_DATA_DIR=") + env +
                                  " is not a trigrasp data folder (it has no kinematics/hands)");
    }
    return fs::absolute(env).lexically_normal().string();
  }
  for (const fs::path& dir : BinaryFolders()) {
    for (fs::path a = dir; !a.empty(); a = a.parent_path()) {
      if (IsDataFolder(a / "share" / "trigrasp")) return (a / "share" / "trigrasp").string();
      if (a == a.root_path()) break;
    }
  }
  if (IsDataFolder(TRIGRASP_INSTALL_DATADIR)) return TRIGRASP_INSTALL_DATADIR;
  throw std::invalid_argument(
      "trigrasp's bundled data (hands, objects) was not found: not in share/trigrasp above the "
      "program, nor in " TRIGRASP_INSTALL_DATADIR "; set TRIGRASP_DATA_DIR to that folder");
}

}  // namespace trigrasp::meshes
