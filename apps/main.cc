// The bagflow command-line tool. Exit codes: 0 ok, 1 runtime failure or internal error, 2 bad input, 130 a
// run interrupted (its outputs written).
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "apps/command.h"
#include "core/error.h"
#include "core/log.h"

int main(int argc, char** argv) {
  using namespace bagflow;
  CLI::App app{"bagflow: model-based control of DCV baggage handling systems, with SUMO co-simulation"};
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "log progress and decisions on stderr");
  apps::CommandResult result;
  apps::RegisterRunCommand(app, result);
  apps::RegisterValidateCommand(app, result);
  apps::RegisterExportSumoCommand(app, result);
  apps::RegisterReachCommand(app, result);
  apps::RegisterReportCommand(app, result);
  apps::RegisterDiagnoseCommand(app, result);
  apps::RegisterCompareCommand(app, result);
  apps::RegisterSynthFeedbackCommand(app, result);
  apps::RegisterSynthL2Command(app, result);
  apps::RegisterTwoLevelStudyCommand(app, result);
  apps::RegisterTravelTimeCommand(app, result);
  apps::RegisterStressCommand(app, result);
  apps::RegisterCalibrateCommand(app, result);
  apps::RegisterReplayCommand(app, result);
  apps::RegisterSweepCommand(app, result);
  apps::RegisterGenerateCommand(app, result);
  app.parse_complete_callback(
      [&] { core::SetLogLevel(verbose ? core::LogLevel::kInfo : core::LogLevel::kWarning); });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the parse error
    return code == 0 ? 0 : 2;
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "bagflow: error: %s\n", e.what());
    return 2;
  } catch (const core::RuntimeError& e) {
    std::fprintf(stderr, "bagflow: failed: %s\n", e.what());
    return 1;
  } catch (const core::InternalError& e) {  // a bug: what() starts "internal error"
    std::fprintf(stderr, "bagflow: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bagflow: failed: %s\n", e.what());
    return 1;
  }
  return result.exit_code;
}
