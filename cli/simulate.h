#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "alloc/sim/simulation.h"

namespace thrustspace::cli {

// `thrustspace simulate LAYOUT [--scenario F] [--fail IDS] [--fail-at S] [--allocator A]
// [--modulator pwpf|pwm] [--duration S] --out DIR [--json] [--strict]`: paper 1's closed-loop
// manoeuvre. Writes DIR/simulation.csv, DIR/summary.json and the PNG plots. With --strict a failed
// verdict sets exit_code to 1.
void AddSimulateCommand(CLI::App& app, int& exit_code);

// The time history as CSV (alloc/sim/README.md lists the columns) and the summary object of
// `simulate --json` (DESIGN.md keys), shared with `report`.
std::string SimulationCsv(const alloc::sim::SimulationResult& result);
nlohmann::json SimulationSummaryJson(const alloc::sim::SimulationResult& result,
                                     const std::vector<std::string>& files);

}  // namespace thrustspace::cli
