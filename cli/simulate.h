#pragma once

#include <CLI/CLI.hpp>

namespace thrustspace::cli {

// `thrustspace simulate LAYOUT [--scenario F] [--fail IDS] [--fail-at S] [--allocator A]
// [--modulator pwpf|pwm] [--duration S] --out DIR [--json] [--strict]`: paper 1's closed-loop manoeuvre.
// Writes DIR/simulation.csv, DIR/summary.json and the PNG plots. With --strict a failed verdict
// sets exit_code to 1.
void AddSimulateCommand(CLI::App& app, int& exit_code);

}  // namespace thrustspace::cli
