#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace optimize --thrusters N [--redundancy K] [--sphere R] [--radius M] [--z-arm M]
// [--population P] [--generations G] [--seed S] [--threads T] [--reference FILE] --out DIR
// [--json]`: paper 1's GA layout search with pagmo2's NSGA-II; writes the Pareto front (front.json,
// front.png), every front layout as a thrustspace-layout/1 file and summary.md against the
// reference layout.
void AddOptimizeCommand(CLI::App& app);

}  // namespace thrustspace::cli
