// trigrasp: command-line front end. Exit codes (contract §4): 0 done, 1 ran but found no
// acceptable grasp, 2 bad input or usage (one line on stderr, nothing on stdout).

#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "cli/common.h"

int main(int argc, char** argv) {
  CLI::App app{"trigrasp: grasp planning for three-fingered hands"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every command");
  trigrasp::cli::ExitCode code;
  trigrasp::cli::RegisterCommands(app, &code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "trigrasp: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (char& c : msg) {
      if (c == '\n') c = ' ';
    }
    std::cerr << "trigrasp: " << msg << '\n';
    return 2;
  }
  return code.value;
}
