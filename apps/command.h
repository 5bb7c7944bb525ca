#pragma once
/// \file
/// How a `bagflow` subcommand plugs into the CLI. Each command lives in apps/<name>_command.cc and exposes
/// one Register function; main.cc calls them all. A command's callback returns its exit code through
/// `CommandResult`; bad input is reported by throwing core::InputError (exit 2) and runtime failures by
/// core::RuntimeError (exit 1); main.cc prints the message on stderr.

#include <CLI/CLI.hpp>

namespace bagflow::apps {

struct CommandResult {
  int exit_code = 0;
};

void RegisterValidateCommand(CLI::App& app, CommandResult& result);
void RegisterRunCommand(CLI::App& app, CommandResult& result);
void RegisterExportSumoCommand(CLI::App& app, CommandResult& result);
void RegisterReachCommand(CLI::App& app, CommandResult& result);
void RegisterReportCommand(CLI::App& app, CommandResult& result);
void RegisterCompareCommand(CLI::App& app, CommandResult& result);
void RegisterSynthFeedbackCommand(CLI::App& app, CommandResult& result);
void RegisterSynthL2Command(CLI::App& app, CommandResult& result);
void RegisterTwoLevelStudyCommand(CLI::App& app, CommandResult& result);
void RegisterTravelTimeCommand(CLI::App& app, CommandResult& result);
void RegisterStressCommand(CLI::App& app, CommandResult& result);
void RegisterCalibrateCommand(CLI::App& app, CommandResult& result);
void RegisterDiagnoseCommand(CLI::App& app, CommandResult& result);
void RegisterReplayCommand(CLI::App& app, CommandResult& result);
void RegisterSweepCommand(CLI::App& app, CommandResult& result);
void RegisterGenerateCommand(CLI::App& app, CommandResult& result);

}  // namespace bagflow::apps
