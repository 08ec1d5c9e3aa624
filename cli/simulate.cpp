#include "cli/simulate.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "alloc/allocator.h"
#include "alloc/sim/failure_sweep.h"
#include "alloc/sim/scenario.h"
#include "alloc/sim/simulation.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/output_folder.h"
#include "cli/present/plots.h"
#include "cli/progress.h"
#include "cli/shared_options.h"
#include "cli/simulation_outputs.h"
#include "geom/input_error.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;
namespace sim = alloc::sim;

struct SimulateOptions {
  LayoutOptions layout;
  std::string scenario;
  std::optional<std::string> fail;
  std::optional<double> fail_at;
  std::optional<std::string> allocator;
  std::optional<std::string> modulator;
  std::optional<double> duration;
  std::optional<int> fail_all;
  int threads = 0;
  std::string out;
  bool json = false;
  bool strict = false;
};

}  // namespace

std::string SimulationCsv(const sim::SimulationResult& r) {
  std::ostringstream out;
  out << "time_s,q_w,q_x,q_y,q_z,yaw_deg,pitch_deg,roll_deg,p_radps,q_radps,r_radps,error_deg,"
         "torque_command_x_Nm,torque_command_y_Nm,torque_command_z_Nm,torque_mean_x_Nm,torque_mean_"
         "y_Nm,"
         "torque_mean_z_Nm";
  for (const sim::ThrusterUse& t : r.thrusters) out << ",thrust_mean_" << t.id << "_N";
  out << ",propellant_kg\n";
  const sim::TimeHistory& h = r.history;
  char cell[48];
  const auto put = [&](double v) {
    std::snprintf(cell, sizeof cell, ",%.9g", v + 0.0);  // no "-0"
    out << cell;
  };
  for (std::size_t s = 0; s < h.time_s.size(); ++s) {
    std::snprintf(cell, sizeof cell, "%.6f", h.time_s[s]);
    out << cell;
    for (int k = 0; k < 4; ++k) put(h.q_NB[s][k]);
    for (int k = 0; k < 3; ++k) put(h.euler_deg[s][k]);
    for (int k = 0; k < 3; ++k) put(h.omega_radps[s][k]);
    put(h.error_deg[s]);
    for (int k = 0; k < 3; ++k) put(h.torque_command_Nm[s][k]);
    for (int k = 0; k < 3; ++k) put(h.torque_applied_Nm[s][k]);
    for (int i = 0; i < h.thrust_N[s].size(); ++i) put(h.thrust_N[s][i]);
    put(h.propellant_kg[s]);
    out << "\n";
  }
  return out.str();
}

nlohmann::json SimulationSummaryJson(const alloc::sim::SimulationResult& r,
                                     const std::vector<std::string>& files) {
  json thrusters = json::array();
  for (const sim::ThrusterUse& t : r.thrusters) {
    thrusters.push_back({{"id", t.id},
                         {"pulses", t.pulses},
                         {"on_time_s", t.on_time_s},
                         {"impulse_Ns", t.impulse_Ns},
                         {"propellant_kg", t.propellant_kg}});
  }
  return {{"layout", r.layout},
          {"scenario", r.scenario},
          {"allocator", r.allocator},
          {"modulator", r.modulator},
          {"failed", r.failed_ids},
          {"stuck_on", r.stuck_on_ids},
          {"degraded", r.degraded_ids},
          {"failure_time_s", r.failure_time_s},
          {"duration_s", r.duration_s},
          {"step_s", r.step_s},
          {"verdict", r.passed ? "pass" : "fail"},
          {"reason", r.reason},
          {"band_deg", r.band_deg},
          {"settling_time_s", Optional(r.settling_time_s)},
          {"final_error_deg", r.final_error_deg},
          {"max_error_deg", r.max_error_deg},
          {"max_error_after_settling_deg", r.max_error_after_settling_deg},
          {"max_rate_radps", r.max_rate_radps},
          {"propellant_kg", r.propellant_kg},
          {"total_impulse_Ns", r.total_impulse_Ns},
          {"allocations",
           {{"exact", r.allocations_exact},
            {"saturated", r.allocations_saturated},
            {"infeasible", r.allocations_infeasible}}},
          {"thrusters", thrusters},
          {"propulsion_mass",
           {{"thrusters", r.mass.thrusters},
            {"thruster_unit_mass_kg", r.mass.thruster_unit_mass_kg},
            {"thrusters_kg", r.mass.thrusters_kg},
            {"propellant_kg", r.mass.propellant_kg},
            {"tank_kg", r.mass.tank_kg},
            {"other_kg", r.mass.other_kg},
            {"total_kg", r.mass.total_kg}}},
          {"files", files}};
}

namespace {

// One run of the sweep as a JSON record (fail-all.jsonl).
json FailureRunJson(const geom::Layout& layout, const sim::FailureRun& run) {
  return {{"failed", Ids(layout, run.failed)},
          {"failures", run.failed.size()},
          {"verdict", run.passed ? "pass" : "fail"},
          {"reason", run.reason},
          {"settling_time_s", Optional(run.settling_time_s)},
          {"duration_s", run.duration_s},
          {"final_error_deg", run.final_error_deg},
          {"max_error_deg", run.max_error_deg},
          {"propellant_kg", run.propellant_kg},
          {"saturation_fraction", run.saturation_fraction},
          {"static",
           {{"active", run.static_active},
            {"inscribed_radius_Nm", run.static_radius_Nm},
            {"covered", Optional(run.static_covered)},
            {"verdict", run.static_pass() ? "pass" : "fail"}}},
          {"agrees", run.agrees()}};
}

std::string FailureSweepCsv(const geom::Layout& layout, const sim::FailureSweep& sweep) {
  std::ostringstream out;
  out << "failed,failures,verdict,settling_time_s,duration_s,final_error_deg,max_error_deg,"
         "propellant_kg,saturation_fraction,static_active,static_inscribed_radius_Nm,"
         "static_covered,static_verdict,agrees\n";
  char cell[64];
  const auto put = [&](double v) {
    std::snprintf(cell, sizeof cell, ",%.9g", v + 0.0);
    out << cell;
  };
  for (const sim::FailureRun& run : sweep.runs) {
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
    put(run.saturation_fraction);
    out << "," << (run.static_active ? "true" : "false");
    put(run.static_radius_Nm);
    out << "," << (run.static_covered ? (*run.static_covered ? "true" : "false") : "") << ","
        << (run.static_pass() ? "pass" : "fail") << "," << (run.agrees() ? "true" : "false")
        << "\n";
  }
  return out.str();
}

// simulate --fail-all K: the scenario under every failure subset of at most K thrusters.
int RunFailAll(const SimulateOptions& o, const geom::Layout& layout,
               const sim::Scenario& scenario) {
  if (o.fail) {
    throw geom::InputError("--fail-all", "", "no --fail beside it (it flies every subset)",
                           "--fail " + *o.fail);
  }
  const RequiredSphere sphere = ResolveSphere(std::nullopt, layout, geom::Space::kTorque);
  OutputFolder folder(o.out, "--out");
  sim::FailureSweepOptions options;
  options.max_failures = *o.fail_all;
  options.sphere_radius = sphere.radius;
  options.threads = o.threads;
  Progress progress("simulate", "runs");
  options.progress = [&](std::size_t done, std::size_t total) { progress.Update(done, total); };
  const sim::FailureSweep sweep = sim::fly_every_failure(layout, scenario, options, "--fail-all");
  progress.Finish();

  std::string jsonl;
  for (const sim::FailureRun& run : sweep.runs) jsonl += FailureRunJson(layout, run).dump() + "\n";
  // Disagreements first, then the other failed runs: what a reader looks for.
  json disagreements = json::array(), failed = json::array(), rows = json::array();
  for (const sim::FailureRun& run : sweep.runs) {
    if (!run.agrees()) disagreements.push_back(FailureRunJson(layout, run));
  }
  for (const sim::FailureRun& run : sweep.runs) {
    if (run.agrees() && !run.passed) failed.push_back(FailureRunJson(layout, run));
  }
  for (const sim::FailureSweepRow& row : sweep.by_failures) {
    rows.push_back({{"failures", row.failures},
                    {"runs", row.runs},
                    {"passed", row.passed},
                    {"static_passed", row.static_passed},
                    {"disagreements", row.disagreements}});
  }
  const std::vector<std::string> names = {"fail-all.jsonl", "fail-all.csv", "fail-all.png",
                                          "scenario.json", "summary.json"};
  const json summary = {{"layout", layout.name},
                        {"scenario", scenario.name},
                        {"allocator", scenario.allocator},
                        {"max_failures", sweep.max_failures},
                        {"runs", sweep.runs.size()},
                        {"passed", sweep.passed},
                        {"disagreements_count", sweep.disagreements},
                        {"sphere_radius", Optional(sweep.sphere_radius)},
                        {"sphere_source", sphere.source},
                        {"static_criterion", sweep.sphere_radius ? "sphere covered" : "active"},
                        {"by_failures", rows},
                        {"disagreements", disagreements},
                        {"failed_runs", failed},
                        {"files", OutputPaths(o.out, names)}};
  folder.Add("fail-all.jsonl", jsonl);
  folder.Add("fail-all.csv", FailureSweepCsv(layout, sweep));
  folder.Add("fail-all.png", FailureSweepPng(layout.name, sweep));
  folder.Add("scenario.json", sim::scenario_to_json(scenario).dump(2) + "\n");
  const int verdict = o.strict && sweep.passed < static_cast<int>(sweep.runs.size()) ? 1 : 0;
  if (CommitWithSummary(folder, summary.dump(2), o.json)) return verdict;
  std::printf("simulate %s --fail-all %d: %zu runs (%s + %s), %d pass; static verdict: %s\n",
              layout.name.c_str(), sweep.max_failures, sweep.runs.size(),
              scenario.allocator.c_str(), sim::modulator_name(scenario.modulator.kind),
              sweep.passed,
              sweep.sphere_radius ? ("the " + geom::format_number(*sweep.sphere_radius, 6) +
                                     " N·m sphere (" + sphere.source + ") covered")
                                        .c_str()
                                  : "zero torque strictly inside");
  std::printf("  %8s %6s %8s %14s %13s\n", "failures", "runs", "passed", "static passes",
              "disagreements");
  for (const sim::FailureSweepRow& row : sweep.by_failures) {
    std::printf("  %8d %6d %8d %14d %13d\n", row.failures, row.runs, row.passed, row.static_passed,
                row.disagreements);
  }
  int shown = 0;
  const auto show = [&](const sim::FailureRun& run) {
    if (++shown > 30) return;
    std::printf("  %-12s static %s (radius %.4g N·m), closed loop %s - %s\n",
                IdList(layout, run.failed).c_str(), run.static_pass() ? "pass" : "fail",
                run.static_radius_Nm, run.passed ? "pass" : "fail", run.reason.c_str());
  };
  if (sweep.disagreements > 0) std::printf("  static and closed loop disagree:\n");
  for (const sim::FailureRun& run : sweep.runs) {
    if (!run.agrees()) show(run);
  }
  for (const sim::FailureRun& run : sweep.runs) {
    if (run.agrees() && !run.passed) show(run);
  }
  if (shown > 30) std::printf("  ... %d more in fail-all.jsonl\n", shown - 30);
  std::printf(
      "  wrote %s/{fail-all.jsonl, fail-all.csv, fail-all.png, scenario.json, "
      "summary.json}\n",
      o.out.c_str());
  return verdict;
}

int RunSimulate(const SimulateOptions& o) {
  const geom::Layout layout = o.layout.Load();
  sim::Scenario scenario =
      o.scenario.empty() ? sim::Scenario{} : sim::scenario_from_json_file(o.scenario);
  OverrideFailures(layout, o.fail, scenario.failed_ids, scenario.stuck_on_ids,
                   scenario.degraded_ids);
  if (o.fail_at) scenario.failure_time_s = *o.fail_at;
  if (o.allocator) scenario.allocator = *o.allocator;
  if (o.duration) scenario.duration_s = *o.duration;
  if (o.modulator) {
    scenario.modulator.kind =
        *o.modulator == "pwm" ? sim::ModulatorKind::kPwm : sim::ModulatorKind::kPwpf;
  }
  sim::check_scenario(scenario, ScenarioSource(o.scenario));
  if (o.fail_all) return RunFailAll(o, layout, scenario);
  OutputFolder folder(o.out, "--out");

  Progress progress("simulation");
  const sim::SimulationResult r = sim::simulate(layout, scenario, [&](double fraction) {
    progress.Update(static_cast<uint64_t>(fraction * 100), 100);
  });
  progress.Finish();

  SimulationFiles files{SimulationCsv(r), SimulationPngs(r, scenario),
                        sim::scenario_to_json(scenario)};
  const json summary = SimulationSummaryJson(r, SimulationPaths(o.out, files));
  if (WriteSimulation(folder, files, summary, o.json)) return o.strict && !r.passed ? 1 : 0;
  std::printf("simulate %s: %s + %s, %.1f s at %.3g s steps%s\n", r.layout.c_str(),
              r.allocator.c_str(), r.modulator.c_str(), r.duration_s, r.step_s,
              FailureSuffix(r.failed_ids, r.stuck_on_ids, r.degraded_ids).c_str());
  std::printf("  verdict:          %s - %s\n", r.passed ? "pass" : "fail", r.reason.c_str());
  if (r.settling_time_s) std::printf("  settling time:    %.2f s\n", *r.settling_time_s);
  std::printf("  final error:      %.4g deg (max %.4g deg)\n", r.final_error_deg, r.max_error_deg);
  std::printf("  propellant:       %.6g kg\n", r.propellant_kg);
  std::printf("  total impulse:    %.6g N s\n", r.total_impulse_Ns);
  std::printf(
      "  propulsion mass:  %d x %.3g kg thrusters + %.4g kg propellant + %.3g kg tank + "
      "%.3g kg other = %.4g kg\n",
      r.mass.thrusters, r.mass.thruster_unit_mass_kg, r.mass.propellant_kg, r.mass.tank_kg,
      r.mass.other_kg, r.mass.total_kg);
  PrintWrote(o.out, files);
  return o.strict && !r.passed ? 1 : 0;
}

}  // namespace

void AddSimulateCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* command = app.add_subcommand(
      "simulate",
      "closed-loop attitude manoeuvre (paper 1): PD law, allocator, PWPF modulator, on/off "
      "thrusters, failures; writes a CSV, PNG plots and a pass/fail verdict");
  options->layout.AddTo(*command);
  command
      ->add_option("--scenario", options->scenario,
                   "scenario file (thrustspace-scenario/1, alloc/sim/README.md); default: "
                   "paper 1's manoeuvre (0,0,0) -> (10,20,-15) deg yaw, pitch, roll")
      ->check(CLI::ExistingFile);
  AddFailOption(command, options->fail, "overrides the scenario");
  command->add_option("--fail-at", options->fail_at, "time the failures start [s] (default 0)")
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--fail-all", options->fail_all,
                   "fly every failure subset of at most K thrusters (from --fail-at), each beside "
                   "the static verdict of its attainable set (the mission's sphere covered, else "
                   "zero torque inside): fail-all.jsonl, .csv, .png and a summary")
      ->check(CLI::Range(0, 64));
  AddThreadsOption(command, options->threads, "--fail-all's runs");
  command->add_option("--allocator", options->allocator, "allocator (default lp, as in paper 1)")
      ->check(CLI::IsMember(alloc::allocator_names()));
  command->add_option("--modulator", options->modulator, "pwpf (default) or pwm")
      ->check(CLI::IsMember({"pwpf", "pwm"}));
  command
      ->add_option(
          "--duration", options->duration,
          "simulated time [s] (default: the layout's mission.duration_s, else 400); at most 1e7 "
          "integration steps: 1e5 s at the default 10 ms step")
      ->check(CLI::Range(1e-9, 1e6));
  command->add_option("--out", options->out, "output folder (created; its parent must exist)")
      ->required();
  AddJsonFlag(command, options->json, "the summary as JSON");
  AddStrictFlag(command, options->strict, "the verdict is fail (with --fail-all: any run fails)");
  command->callback([options, &exit_code] { exit_code = RunSimulate(*options); });
}

}  // namespace thrustspace::cli
