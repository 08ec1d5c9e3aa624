// thrustspace: exact attainable sets, failure audits and allocators for thruster layouts.
// Exit codes (DESIGN.md): 0 ran, 2 usage error, 3 invalid input, 4 internal error.
#include <CLI/CLI.hpp>
#include <exception>
#include <filesystem>
#include <iostream>

#include "cli/alloc.h"
#include "cli/ams.h"
#include "cli/audit.h"
#include "cli/convert.h"
#include "cli/field_flags.h"
#include "cli/info.h"
#include "cli/optimize.h"
#include "cli/output_guard.h"
#include "cli/progress.h"
#include "cli/reliability.h"
#include "cli/render.h"
#include "cli/report.h"
#include "cli/robust.h"
#include "cli/simulate.h"
#include "cli/simulate_6dof.h"
#include "cli/version.h"
#include "geom/input_error.h"

namespace {

constexpr int kExitUsage = 2;
constexpr int kExitInvalidInput = 3;
constexpr int kExitInternal = 4;

}  // namespace

int main(int argc, char** argv) {
  // A signal removes every temporary output before the process ends (cli/output_guard.h).
  thrustspace::cli::InstallSignalGuard();
  CLI::App app{
      "thrustspace: what torques and forces a thruster layout can produce, exactly; what "
      "survives failures; what each allocator reaches."};
  app.require_subcommand(1);
  app.set_version_flag("--version", thrustspace::cli::VersionLine());
  // Progress bars and steps go to stderr only on a terminal unless asked; these two flags are
  // accepted before or after the command's name (fallthrough).
  bool progress = false;
  bool quiet = false;
  app.add_flag("--progress", progress, "show progress on stderr even when it is not a terminal");
  app.add_flag("--quiet", quiet, "no progress on stderr, even on a terminal")
      ->excludes("--progress");
  app.fallthrough();
  app.parse_complete_callback([&] {
    using thrustspace::cli::ProgressMode;
    thrustspace::cli::SetProgressMode(quiet      ? ProgressMode::kOff
                                      : progress ? ProgressMode::kOn
                                                 : ProgressMode::kAuto);
  });
  // Commands that print a verdict set the exit code (1 with --strict when it is not met).
  int exit_code = 0;
  thrustspace::cli::AddInfoCommand(app);
  thrustspace::cli::AddConvertCommand(app);
  thrustspace::cli::AddAmsCommand(app, exit_code);
  thrustspace::cli::AddRedundancyCommand(app, exit_code);
  thrustspace::cli::AddAllocCommand(app);
  thrustspace::cli::AddCompareCommand(app);
  thrustspace::cli::AddMissionSizeCommand(app);
  thrustspace::cli::AddReliabilityCommand(app, exit_code);
  thrustspace::cli::AddRenderCommands(app);
  thrustspace::cli::AddReportCommand(app, exit_code);
  thrustspace::cli::AddOptimizeCommand(app);
  thrustspace::cli::AddSimulateCommand(app, exit_code);
  thrustspace::cli::AddSimulate6DofCommand(app, exit_code);
  thrustspace::cli::AddAuditCommand(app, exit_code);
  thrustspace::cli::AddMergeCommand(app, exit_code);
  thrustspace::cli::AddRobustCommand(app, exit_code);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : kExitUsage;
  } catch (const thrustspace::geom::InputError& error) {
    std::cerr << "error: " << thrustspace::cli::AsCommandLineError(error).what() << "\n";
    return kExitInvalidInput;
  } catch (const std::filesystem::filesystem_error& error) {
    // A path the system refuses (too long, a component not a folder, no permission): the
    // input named it, so it is invalid input, not an internal error.
    std::cerr << "error: "
              << (error.path1().empty() ? std::string("a path") : error.path1().string())
              << ": expected a usable path, found \"" << error.code().message() << "\"\n";
    return kExitInvalidInput;
  } catch (const std::exception& error) {
    std::cerr << "internal error: " << error.what() << "\n";
    return kExitInternal;
  }
  return exit_code;
}
