#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "alloc/sim/failure_sweep.h"
#include "cli/output_folder.h"
#include "geom/layout.h"

namespace thrustspace::cli {

// The shape `simulate` and `simulate-6dof` share: a scenario from its file (or the defaults),
// overridden by flags and checked under the file's name; one run; its time history, figures, the
// scenario as run and a summary written into one output folder.

// The name range errors of a scenario are reported under: the file, or "flags".
std::string ScenarioSource(const std::string& scenario_path);

// With --fail given (failure events: ID, ID:off, ID:on, ID:degraded, group:GID), the scenario's
// failed, stuck-on and degraded ids become those of the events (geom::failure_effect).
void OverrideFailures(const geom::Layout& layout, const std::optional<std::string>& fail,
                      std::vector<std::string>& failed_ids, std::vector<std::string>& stuck_on_ids,
                      std::vector<std::string>& degraded_ids);

struct SimulationFiles {
  std::string csv;                                        // simulation.csv
  std::vector<std::pair<std::string, std::string>> pngs;  // name, PNG bytes
  nlohmann::json
      scenario;  // scenario.json: the scenario as run, flags applied (--scenario reads it)
};

// The paths written, in order: simulation.csv, the figures, scenario.json, summary.json.
std::vector<std::string> SimulationPaths(const std::string& out, const SimulationFiles& files);

// Writes the files and summary.json into `folder` and commits it; with `print_json` the summary
// goes to stdout and true is returned.
bool WriteSimulation(OutputFolder& folder, const SimulationFiles& files,
                     const nlohmann::json& summary, bool print_json);

// --fail-all (simulate, simulate-6dof): the sweep's files in `folder` (fail-all.jsonl, .csv, .png,
// scenario.json, summary.json) and its text, or with `print_json` the summary on stdout. Returns
// the exit code: 1 with `strict` when any run fails.
struct FailureSweepText {
  std::string command;        // "simulate"
  std::string controller;     // "lp + pwpf"
  std::string criterion;      // the static verdict's, as a phrase
  std::string sphere_source;  // "mission.required_torque_Nm", "none"
};
// The sweep's table by number of failures as JSON rows (summary.json, the report).
nlohmann::json FailureSweepRowsJson(const alloc::sim::FailureSweep& sweep);
int WriteFailureSweep(OutputFolder& folder, const geom::Layout& layout,
                      const alloc::sim::FailureSweep& sweep, const std::string& out,
                      const nlohmann::json& scenario, const FailureSweepText& text, bool print_json,
                      bool strict);

// "  wrote OUT/{simulation.csv, scenario.json, summary.json, euler, rates .png}"
void PrintWrote(const std::string& out, const SimulationFiles& files);

}  // namespace thrustspace::cli
