#include "cli/simulation_outputs.h"

#include <cstdio>
#include <sstream>

#include "cli/json_util.h"
#include "cli/present/plots.h"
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

namespace {

// One run of the sweep as a JSON record (fail-all.jsonl).
nlohmann::json FailureRunJson(const geom::Layout& layout, const alloc::sim::FailureRun& run) {
  return {{"failed", Ids(layout, run.failed)},
          {"failures", run.failed.size()},
          {"verdict", run.passed ? "pass" : "fail"},
          {"reason", run.reason},
          {"settling_time_s", Optional(run.settling_time_s)},
          {"duration_s", run.duration_s},
          {"final_error_deg", run.final_error_deg},
          {"max_error_deg", run.max_error_deg},
          {"propellant_kg", run.propellant_kg},
          {"impulse_Ns", run.impulse_Ns},
          {"final_position_error_m", Optional(run.final_position_error_m)},
          {"saturation_fraction", run.saturation_fraction},
          {"max_rate_radps", run.max_rate_radps},
          {"w_mf_failure", Optional(run.w_mf_failure)},
          {"diagnosis", run.diagnosis.empty() ? nlohmann::json() : nlohmann::json(run.diagnosis)},
          {"static",
           {{"active", run.static_active},
            {"inscribed_radius", run.static_radius_Nm},
            {"covered", Optional(run.static_covered)},
            {"verdict", run.static_pass() ? "pass" : "fail"}}},
          {"agrees", run.agrees()}};
}

std::string FailureSweepCsv(const geom::Layout& layout, const alloc::sim::FailureSweep& sweep) {
  std::ostringstream out;
  out << "failed,failures,verdict,settling_time_s,duration_s,final_error_deg,max_error_deg,"
         "propellant_kg,impulse_Ns,final_position_error_m,saturation_fraction,static_active,"
         "static_inscribed_radius,"
         "static_covered,static_verdict,agrees\n";
  char cell[64];
  const auto put = [&](double v) {
    std::snprintf(cell, sizeof cell, ",%.9g", v + 0.0);
    out << cell;
  };
  for (const alloc::sim::FailureRun& run : sweep.runs) {
    std::string ids;
    for (int i : run.failed) ids += (ids.empty() ? "" : " ") + layout.thrusters[i].id;
    out << "\"" << ids << "\"," << run.failed.size() << "," << (run.passed ? "pass" : "fail")
        << ",";
    if (run.settling_time_s) {
      std::snprintf(cell, sizeof cell, "%.9g", *run.settling_time_s);
      out << cell;
    }
    put(run.duration_s);
    put(run.final_error_deg);
    put(run.max_error_deg);
    put(run.propellant_kg);
    put(run.impulse_Ns);
    out << ",";
    if (run.final_position_error_m) {
      std::snprintf(cell, sizeof cell, "%.9g", *run.final_position_error_m);
      out << cell;
    }
    put(run.saturation_fraction);
    out << "," << (run.static_active ? "true" : "false");
    put(run.static_radius_Nm);
    out << "," << (run.static_covered ? (*run.static_covered ? "true" : "false") : "") << ","
        << (run.static_pass() ? "pass" : "fail") << "," << (run.agrees() ? "true" : "false")
        << "\n";
  }
  return out.str();
}

}  // namespace

nlohmann::json FailureSweepRowsJson(const alloc::sim::FailureSweep& sweep) {
  nlohmann::json rows = nlohmann::json::array();
  for (const alloc::sim::FailureSweepRow& row : sweep.by_failures) {
    rows.push_back({{"failures", row.failures},
                    {"runs", row.runs},
                    {"passed", row.passed},
                    {"static_passed", row.static_passed},
                    {"disagreements", row.disagreements}});
  }
  return rows;
}

int WriteFailureSweep(OutputFolder& folder, const geom::Layout& layout,
                      const alloc::sim::FailureSweep& sweep, const std::string& out,
                      const nlohmann::json& scenario, const FailureSweepText& text, bool print_json,
                      bool strict) {
  using nlohmann::json;
  std::string jsonl;
  for (const alloc::sim::FailureRun& run : sweep.runs)
    jsonl += FailureRunJson(layout, run).dump() + "\n";
  // Disagreements first, then the other failed runs: what a reader looks for.
  json disagreements = json::array(), failed = json::array(), rows = json::array();
  for (const alloc::sim::FailureRun& run : sweep.runs) {
    if (!run.agrees()) disagreements.push_back(FailureRunJson(layout, run));
  }
  for (const alloc::sim::FailureRun& run : sweep.runs) {
    if (run.agrees() && !run.passed) failed.push_back(FailureRunJson(layout, run));
  }
  rows = FailureSweepRowsJson(sweep);
  const std::vector<std::string> names = {"fail-all.jsonl", "fail-all.csv", "fail-all.png",
                                          "scenario.json", "summary.json"};
  const json summary = {{"layout", layout.name},
                        {"command", text.command},
                        {"scenario", scenario.value("name", std::string())},
                        {"controller", text.controller},
                        {"space", sweep.space},
                        {"max_failures", sweep.max_failures},
                        {"runs", sweep.runs.size()},
                        {"passed", sweep.passed},
                        {"disagreements_count", sweep.disagreements},
                        {"sphere_radius", Optional(sweep.sphere_radius)},
                        {"sphere_source", text.sphere_source},
                        {"static_criterion", text.criterion},
                        {"by_failures", rows},
                        {"disagreements", disagreements},
                        {"failed_runs", failed},
                        {"files", OutputPaths(out, names)}};
  folder.Add("fail-all.jsonl", jsonl);
  folder.Add("fail-all.csv", FailureSweepCsv(layout, sweep));
  folder.Add("fail-all.png", FailureSweepPng(layout.name, sweep));
  folder.Add("scenario.json", scenario.dump(2) + "\n");
  const int verdict = strict && sweep.passed < static_cast<int>(sweep.runs.size()) ? 1 : 0;
  if (CommitWithSummary(folder, summary.dump(2), print_json)) return verdict;
  std::printf("%s %s --fail-all %d: %zu runs (%s), %d pass; static verdict: %s\n",
              text.command.c_str(), layout.name.c_str(), sweep.max_failures, sweep.runs.size(),
              text.controller.c_str(), sweep.passed, text.criterion.c_str());
  std::printf("  %8s %6s %8s %14s %13s\n", "failures", "runs", "passed", "static passes",
              "disagreements");
  for (const alloc::sim::FailureSweepRow& row : sweep.by_failures) {
    std::printf("  %8d %6d %8d %14d %13d\n", row.failures, row.runs, row.passed, row.static_passed,
                row.disagreements);
  }
  int shown = 0;
  const auto show = [&](const alloc::sim::FailureRun& run) {
    if (++shown > 30) return;
    std::printf("  %-12s static %s (radius %.4g), closed loop %s - %s\n",
                IdList(layout, run.failed).c_str(), run.static_pass() ? "pass" : "fail",
                run.static_radius_Nm, run.passed ? "pass" : "fail", run.reason.c_str());
    if (!run.diagnosis.empty()) std::printf("  %-12s %s\n", "", run.diagnosis.c_str());
  };
  if (sweep.disagreements > 0) std::printf("  static and closed loop disagree:\n");
  for (const alloc::sim::FailureRun& run : sweep.runs) {
    if (!run.agrees()) show(run);
  }
  if (sweep.runs.size() - sweep.passed > static_cast<std::size_t>(sweep.disagreements)) {
    std::printf("  the other failed runs:\n");
  }
  for (const alloc::sim::FailureRun& run : sweep.runs) {
    if (run.agrees() && !run.passed) show(run);
  }
  if (shown > 30) std::printf("  ... %d more in fail-all.jsonl\n", shown - 30);
  std::printf(
      "  wrote %s/{fail-all.jsonl, fail-all.csv, fail-all.png, scenario.json, "
      "summary.json}\n",
      out.c_str());
  return verdict;
}

}  // namespace thrustspace::cli
