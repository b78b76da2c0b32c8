#pragma once
// Atomic replacement of a file: write a temporary beside the target, then CommitTemporary.

#include <string>

namespace trigrasp::dataset::internal {

/// A temporary name beside `path` not used by this process before: "<path>.tmp.<pid>.<n>".
std::string TemporaryName(const std::string& path);

/// True for names TemporaryName makes (leftovers of killed runs can be recognised and removed).
bool IsTemporaryName(const std::string& file_name);

/// @brief fsync `tmp`, rename it over `path`, fsync the folder. On failure removes `tmp` and
/// throws std::runtime_error("cannot write '<path>': <reason>").
void CommitTemporary(const std::string& tmp, const std::string& path);

/// @brief Writes `text` to `path` atomically (TemporaryName, write, CommitTemporary).
/// @throws std::runtime_error naming the path.
void WriteTextAtomically(const std::string& path, const std::string& text);

}  // namespace trigrasp::dataset::internal
