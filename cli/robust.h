#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace robust LAYOUT [--fail IDS] [--max-failures K] [--samples N] [--seed S] [--space S]
// [--sphere R] [--gap G] [--no-margins] [--jsonl F] [--json] [--strict]`: what the layout
// guarantees under its `uncertainty` (geom/robust.h).
void AddRobustCommand(CLI::App& app, int& exit_code);

}  // namespace thrustspace::cli
