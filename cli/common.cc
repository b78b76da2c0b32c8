#include "cli/common.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "json/output.h"

namespace trigrasp::cli {

void AddCommonOptions(CLI::App* cmd, CommonArgs* args, const std::string& details,
                      const std::string& example) {
  cmd->add_option("--out,-o", args->out, "Write the output here (atomically) instead of stdout");
  cmd->add_flag(
      "--quiet,-q", args->quiet,
      "No progress lines on stderr (they are shown only on a terminal); errors still are");
  std::string footer = details;
  if (!footer.empty() && footer.back() != '\n') footer += '\n';
  footer += "Example:\n" + example;
  cmd->footer(footer);
}

void WriteOutput(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::cout << text << '\n';
    std::cout.flush();
    return;
  }
  try {
    json::WriteFileAtomically(path, text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

std::string ReadTextFile(const std::string& path) {
  if (path == "-") {
    return std::string(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Progress(bool quiet, const std::string& line) {
  if (quiet || ::isatty(STDERR_FILENO) == 0) return;
  std::cerr << "trigrasp: " << line << '\n';
}

}  // namespace trigrasp::cli
