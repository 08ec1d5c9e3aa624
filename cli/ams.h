#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace ams LAYOUT [--fail IDS] [--space S] [--sphere R] [--force-scale L] [--vertices]
// [--json]`: the exact attainable set.
void AddAmsCommand(CLI::App& app, int& exit_code);

// `thrustspace redundancy LAYOUT [--fail IDS] [--space S] [--json]`: Crawford's hyperplane-cut
// test, critical hyperplanes and minimal cut sets.
void AddRedundancyCommand(CLI::App& app, int& exit_code);

}  // namespace thrustspace::cli
