#pragma once
// Every command registers itself here; see commands.cc.

#include <CLI/CLI.hpp>

#include "cli/common.h"

namespace trigrasp::cli {

/// Adds every trigrasp subcommand to `app`; callbacks set `*code`.
void RegisterCommands(CLI::App& app, ExitCode* code);

// One function per command, each defined in <name>_command.cc.
void AddQualityCommand(CLI::App& app, ExitCode* code);
void AddInfoCommand(CLI::App& app, ExitCode* code);
void AddFitCommand(CLI::App& app, ExitCode* code);
void AddFkCommand(CLI::App& app, ExitCode* code);
void AddPlanCommand(CLI::App& app, ExitCode* code);
void AddValidateCommand(CLI::App& app, ExitCode* code);
void AddViewCommand(CLI::App& app, ExitCode* code);
/// `batch` and `dataset merge` (batch_command.cc).
void AddBatchCommand(CLI::App& app, ExitCode* code);

}  // namespace trigrasp::cli
