#include "dataset/internal/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace trigrasp::dataset::internal {
namespace {

// fsync of a file or folder by path; false with errno set on failure.
bool SyncPath(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_DIRECTORY : 0) | O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  errno = err;
  return ok;
}

std::string Folder(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

std::string TemporaryName(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

bool IsTemporaryName(const std::string& file_name) {
  const size_t at = file_name.rfind(".tmp.");
  if (at == std::string::npos) return false;
  const std::string rest = file_name.substr(at + 5);
  const size_t dot = rest.find('.');
  return dot != std::string::npos && dot > 0 && dot + 1 < rest.size() &&
         rest.find_first_not_of("0123456789.") == std::string::npos &&
         rest.find('.', dot + 1) == std::string::npos;
}

void CommitTemporary(const std::string& tmp, const std::string& path) {
  auto fail = [&](const char* step) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + step + ": " + reason);
  };
  if (!SyncPath(tmp, false)) fail("fsync");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename");
  // The rename itself is durable once the folder is synced.
  SyncPath(Folder(path), true);
}

void WriteTextAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = TemporaryName(path);
  std::FILE* f = std::fopen(tmp.c_str(), "wbx");
  if (f == nullptr) {
    throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  }
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': write failed");
  }
  CommitTemporary(tmp, path);
}

}  // namespace trigrasp::dataset::internal
