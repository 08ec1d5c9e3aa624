#include "cli/simulation_outputs.h"

#include <cstdio>

#include "cli/shared_options.h"
#include "geom/failure_events.h"

namespace thrustspace::cli {

std::string ScenarioSource(const std::string& scenario_path) {
  return scenario_path.empty() ? "flags" : scenario_path;
}

void OverrideFailures(const geom::Layout& layout, const std::optional<std::string>& fail,
                      std::vector<std::string>& failed_ids, std::vector<std::string>& stuck_on_ids,
                      std::vector<std::string>& degraded_ids) {
  if (!fail) return;
  const geom::FailureEffect effect =
      geom::failure_effect(layout, geom::parse_failure_events(layout, *fail, "--fail"));
  const auto ids = [&](const std::vector<int>& indices) {
    std::vector<std::string> out;
    for (int i : indices) out.push_back(layout.thrusters[i].id);
    return out;
  };
  failed_ids = ids(effect.failed);
  stuck_on_ids = ids(effect.stuck_on);
  degraded_ids = ids(effect.degraded);
}

std::vector<std::string> SimulationPaths(const std::string& out, const SimulationFiles& files) {
  std::vector<std::string> names{"simulation.csv"};
  for (const auto& [name, bytes] : files.pngs) names.push_back(name);
  names.push_back("scenario.json");
  names.push_back("summary.json");
  return OutputPaths(out, names);
}

bool WriteSimulation(OutputFolder& folder, const SimulationFiles& files,
                     const nlohmann::json& summary, bool print_json) {
  folder.Add("simulation.csv", files.csv);
  for (const auto& [name, bytes] : files.pngs) folder.Add(name, bytes);
  folder.Add("scenario.json", files.scenario.dump(2) + "\n");
  return CommitWithSummary(folder, summary.dump(2), print_json);
}

void PrintWrote(const std::string& out, const SimulationFiles& files) {
  std::string figures;
  for (const auto& [name, bytes] : files.pngs) {
    figures += (figures.empty() ? "" : ", ") + name.substr(0, name.rfind('.'));
  }
  std::printf("  wrote %s/{simulation.csv, scenario.json, summary.json, %s .png}\n", out.c_str(),
              figures.c_str());
}

}  // namespace thrustspace::cli
