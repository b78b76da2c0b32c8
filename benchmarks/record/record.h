#pragma once
// Results files of the benchmark binaries (benchmarks/results/*.md): each says how it was made —
// the command, the commit, the machine and its load — above the figures.

#include <string>

namespace trigrasp::benchmarks {

/// @brief The heading of a results file: "# <title>", then the command line (argv), the git
/// commit of the build, the machine (CPU model, cores), the load average and the UTC time.
std::string RecordHeader(const std::string& title, int argc, char** argv);

/// Writes `text` to `path` (temporary file + rename, so a failed run leaves the old record).
/// @throws std::runtime_error naming the path when it cannot be written.
void WriteRecord(const std::string& path, const std::string& text);

}  // namespace trigrasp::benchmarks
