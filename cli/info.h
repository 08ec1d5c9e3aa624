#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace info LAYOUT [--json]`: the layout summary, effectiveness matrices, exact ranks and
// paper 1's algebraic feasibility test in each space the layout has.
void AddInfoCommand(CLI::App& app);

}  // namespace thrustspace::cli
