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
#include "cli/failure_sweep_spread.h"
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
  std::optional<double> rate_limit;
  std::optional<int> fail_all;
  int threads = 0;
  std::string out;
  bool json = false;
  bool strict = false;
  SweepSpread spread;  // --shard, --shard-out, --mpi (with --fail-all)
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
          {"late_window_start_s", r.late_window_start_s},
          {"late_error_mean_deg", r.late_error_mean_deg},
          {"late_error_max_deg", r.late_error_max_deg},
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

// simulate --fail-all K: the scenario under every failure subset of at most K thrusters.
int RunFailAll(const SimulateOptions& o, const geom::Layout& layout,
               const sim::Scenario& scenario) {
  if (o.fail) {
    throw geom::InputError("--fail-all", "", "no --fail beside it (it flies every subset)",
                           "--fail " + *o.fail);
  }
  const RequiredSphere sphere = ResolveSphere(std::nullopt, layout, geom::Space::kTorque);
  sim::FailureSweepOptions options;
  options.max_failures = *o.fail_all;
  options.sphere_radius = sphere.radius;
  options.threads = o.threads;
  Progress progress("simulate", "runs");
  options.progress = [&](std::size_t done, std::size_t total) { progress.Update(done, total); };
  SweepJob job = MakeSweepJob("simulate", o.layout, o.out, o.json, o.strict);
  job.scenario = sim::scenario_to_json(scenario);
  job.text = {"simulate", scenario.allocator + " + " + sim::modulator_name(scenario.modulator.kind),
              sphere.radius ? "the " + geom::format_number(*sphere.radius, 6) + " N·m sphere (" +
                                  sphere.source + ") covered"
                            : "zero torque strictly inside",
              sphere.source};
  return RunFailureSweep(job, layout, o.spread, options, [&](const sim::FailureSweepOptions& part) {
    sim::FailureSweep sweep = sim::fly_every_failure(layout, scenario, part, "--fail-all");
    progress.Finish();
    return sweep;
  });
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
  if (o.rate_limit) scenario.gains.max_rate_radps = *o.rate_limit;
  if (o.modulator) {
    scenario.modulator.kind =
        *o.modulator == "pwm" ? sim::ModulatorKind::kPwm : sim::ModulatorKind::kPwpf;
  }
  sim::check_scenario(scenario, ScenarioSource(o.scenario));
  if (o.fail_all) return RunFailAll(o, layout, scenario);
  RequireFailAllForSpread(o.spread);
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
  AddSweepSpreadOptions(*command, options->spread);
  command->add_option("--allocator", options->allocator, "allocator (default lp, as in paper 1)")
      ->check(CLI::IsMember(alloc::allocator_names()));
  command
      ->add_option("--rate-limit", options->rate_limit,
                   "limit the PD law's commanded body rate to this norm [rad/s] (scenario "
                   "gains.max_rate_radps; Eq. 18 unchanged below it): 0.1 flies every pair of "
                   "configuration 3 (alloc/sim/README.md)")
      ->check(CLI::Range(1e-6, 10.0));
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
