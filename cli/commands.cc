#include "cli/commands.h"

namespace trigrasp::cli {

// Every command, in the order `trigrasp --help` lists them.
void RegisterCommands(CLI::App& app, ExitCode* code) {
  AddQualityCommand(app, code);
  AddFkCommand(app, code);
  AddInfoCommand(app, code);
  AddFitCommand(app, code);
  AddValidateCommand(app, code);
  AddViewCommand(app, code);
  AddPlanCommand(app, code);
  AddBatchCommand(app, code);
}

}  // namespace trigrasp::cli
