#pragma once
// Helpers shared by the fuzz targets (tests/fuzz/*_fuzzer.cc): a per-process scratch folder for
// inputs that the libraries read from files, and an invariant check that aborts (so libFuzzer and
// the corpus replay test both report it as a crash, with the message).

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace trigrasp::fuzz {

/// A folder private to this process, created on first use, removed at exit.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("trigrasp-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(
          std::filesystem::temp_directory_path() / ("trigrasp-fuzz-" + std::to_string(::getpid())),
          ec);
    });
    return d;
  }();
  return dir;
}

/// Writes `size` bytes to `ScratchDir()/name` (truncating) and returns the path.
inline std::string WriteScratchFile(const std::string& name, const void* data, size_t size) {
  const std::filesystem::path path = ScratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path.string();
}

}  // namespace trigrasp::fuzz

/// An invariant of the code under test: a violation is a finding (abort with the condition).
#define TRIGRASP_FUZZ_CHECK(cond)                                                                \
  do {                                                                                           \
    if (!(cond)) {                                                                               \
      std::fprintf(stderr, "fuzz invariant violated at %s:%d: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                              \
    }                                                                                            \
  } while (0)
