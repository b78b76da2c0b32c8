#include "cli/commands.h"

namespace trigrasp::cli {

// Commands are added here as their <name>_command.cc lands.
void RegisterCommands(CLI::App& app, ExitCode* code) {
  AddQualityCommand(app, code);
  AddFkCommand(app, code);
  AddInfoCommand(app, code);
  AddFitCommand(app, code);
  AddValidateCommand(app, code);
  (void)app;
  (void)code;
  AddViewCommand(app, code);
  AddPlanCommand(app, code);
  AddBatchCommand(app, code);
}

}  // namespace trigrasp::cli
