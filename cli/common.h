#pragma once
// Helpers shared by the trigrasp commands: errors that end in exit 2, output to stdout or a file.

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace trigrasp::cli {

/// Bad input or usage: main() prints "trigrasp: <what>" on one line and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Exit code a command asks for (0 done, 1 ran but found nothing acceptable; 2 is thrown).
struct ExitCode {
  int value = 0;
};

/// The options every command takes: where the document goes and whether progress is shown.
struct CommonArgs {
  std::string out;     ///< --out FILE: write the document there (atomically); "" or "-" = stdout.
  bool quiet = false;  ///< --quiet: no progress or "wrote" lines on stderr (errors still are).
};

/// @brief Adds the common options (--out,-o and --quiet,-q) to `cmd`, bound to `*args`, and its
/// help footer: `details` (may be empty), then "Example:" and the example lines.
void AddCommonOptions(CLI::App* cmd, CommonArgs* args, const std::string& details,
                      const std::string& example);

/// Writes `text` (plus a newline) to stdout when `path` is empty or "-", else atomically to `path`
/// (json::WriteFileAtomically). On failure a UsageError names the path.
void WriteOutput(const std::string& path, const std::string& text);

/// Reads a whole file ("-" = stdin); throws UsageError naming the path when it cannot.
std::string ReadTextFile(const std::string& path);

/// Prints "trigrasp: <line>" on stderr when stderr is a terminal and `quiet` is false: progress
/// for people watching long work, never mixed into output that a script reads.
void Progress(bool quiet, const std::string& line);

}  // namespace trigrasp::cli
