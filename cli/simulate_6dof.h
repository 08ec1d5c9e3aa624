#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "alloc/sim/six_dof.h"

namespace thrustspace::cli {

// `thrustspace simulate-6dof LAYOUT [--fail IDS] [--scenario F] [--duration S] [--policy-cache DIR]
// [--threads T] --out DIR [--json] [--strict]`: paper 2's dynamic-programming 6-DOF control of a
// SPHERES-type layout. Writes DIR/simulation.csv, DIR/summary.json and the PNG plots.
void AddSimulate6DofCommand(CLI::App& app, int& exit_code);

// The time history as CSV (alloc/sim/README.md lists the columns), the summary object, the plots
// as (file name, PNG bytes).
std::string SixDofCsv(const alloc::sim::SixDofResult& result);
nlohmann::json SixDofSummaryJson(const alloc::sim::SixDofResult& result,
                                 const std::vector<std::string>& files);
std::vector<std::pair<std::string, std::string>> SixDofPngs(const alloc::sim::SixDofResult& result);

}  // namespace thrustspace::cli
