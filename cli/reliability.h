#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace mission-size --dimensions D --duration S --failure-rate L --target R [--json]`.
void AddMissionSizeCommand(CLI::App& app);

// `thrustspace reliability LAYOUT [--duration S] [--method auto|enumeration|cut-sets]
// [--space S] [--curve FILE] [--points N] [--json]`.
void AddReliabilityCommand(CLI::App& app, int& exit_code);

}  // namespace thrustspace::cli
