#include "cli/simulate_6dof.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "alloc/sim/baseline_sweep.h"
#include "cli/failure_sweep_spread.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/output_folder.h"
#include "cli/progress.h"
#include "cli/shared_options.h"
#include "cli/simulation_outputs.h"
#include "geom/input_error.h"
#include "render/plot.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;
namespace sim = alloc::sim;

struct Simulate6DofOptions {
  LayoutOptions layout;
  std::string scenario;
  std::optional<std::string> fail;
  std::optional<double> duration;
  std::optional<std::string> policy_cache;
  std::optional<int> fail_all;
  std::optional<std::string> controller;
  std::optional<std::string> baseline_sweep;
  bool fit_reference = false;
  std::optional<std::string> w_mf_tries;
  int threads = 0;
  std::string out;
  bool json = false;
  bool strict = false;
  SweepSpread spread;  // --shard, --shard-out, --mpi (with --fail-all)
};

// Paper 2 Table 4's column for a controller.
struct PaperColumn {
  double settling_s, impulse_Ns, position_cm, attitude_deg;
};
PaperColumn Table4(const std::string& controller) {
  return controller == "lyapunov" ? PaperColumn{243.7, 4.62, 16.67, 1.06}
                                  : PaperColumn{238.5, 2.03, 14.01, 0.52};
}

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

std::string Title(const sim::SixDofResult& r, const std::string& what) {
  std::string title = what + " - " + r.layout + ", " + r.scenario;
  return title + FailureSuffix(r.failed_ids, r.stuck_on_ids, r.degraded_ids);
}

render::Series Component(const std::string& name, const std::vector<double>& t,
                         const std::vector<Eigen::Vector3d>& v, int k, double scale = 1.0) {
  render::Series s{name, t, std::vector<double>(t.size()), false};
  for (std::size_t i = 0; i < t.size(); ++i) s.y[i] = v[i][k] * scale;
  return s;
}

// --fit-reference: the DP run of `scenario` and the reference models fitted to it (Table 3's way).
struct ReferenceFitRun {
  sim::SixDofResult dp;
  sim::LyapunovGains gains;
  std::vector<double> rms;
};
ReferenceFitRun FitReference(const geom::Layout& layout, const sim::SixDofScenario& scenario,
                             const sim::SixDofOptions& options) {
  sim::SixDofScenario dp = scenario;
  dp.controller = sim::SixDofController::kDynamicProgramming;
  sim::SixDofOptions quiet = options;
  quiet.progress = nullptr;
  ReferenceFitRun run;
  run.dp = sim::simulate_six_dof(layout, dp, quiet);
  run.gains = sim::fit_lyapunov_gains(run.dp, scenario.lyapunov, scenario.step_s, &run.rms);
  return run;
}

json GainsJson(const sim::LyapunovGains& k) {
  const auto v = [](const Eigen::Vector3d& x) { return json{x[0], x[1], x[2]}; };
  return {{"k1", v(k.k1)}, {"k2", v(k.k2)}, {"k3", v(k.k3)}, {"k4", v(k.k4)}};
}

json FitJson(const ReferenceFitRun& fit) {
  return {{"gains", GainsJson(fit.gains)},
          {"rms", fit.rms},
          {"dp_verdict", fit.dp.passed ? "pass" : "fail"},
          {"dp_settling_time_s", Optional(fit.dp.settling_time_s)},
          {"dp_impulse_to_settling_Ns", fit.dp.impulse_to_settling_Ns}};
}

void PrintGains(const sim::LyapunovGains& k) {
  std::printf(
      "  reference models fitted to the DP run: K1 = (%.4g, %.4g, %.4g), K2 = (%.4g, %.4g, "
      "%.4g), K3 = (%.4g, %.4g, %.4g), K4 = (%.4g, %.4g, %.4g)\n",
      k.k1[0], k.k1[1], k.k1[2], k.k2[0], k.k2[1], k.k2[2], k.k3[0], k.k3[1], k.k3[2], k.k4[0],
      k.k4[1], k.k4[2]);
}

// --baseline-sweep R1:R2:STEP: the distances R1, R1 + STEP, ... up to R2 (at most 101).
std::vector<double> ParseDistances(const std::string& text) {
  const auto refuse = [&] {
    throw geom::InputError("--baseline-sweep", "",
                           "R1:R2:STEP with 0 < R1 <= R2 <= 1e4 [m], STEP > 0 and at most 101 "
                           "distances (e.g. 5:15:1)",
                           text);
  };
  double r1 = 0, r2 = 0, step = 0;
  char end = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf:%lf%c", &r1, &r2, &step, &end) != 3) refuse();
  if (!(r1 > 0 && r1 <= r2 && r2 <= 1e4 && step > 0) || (r2 - r1) / step > 100 + 1e-9) refuse();
  std::vector<double> out;
  for (int k = 0; r1 + k * step <= r2 + 1e-9 * step; ++k) out.push_back(r1 + k * step);
  return out;
}

json BaselineRunJson(const sim::BaselineRun& r) {
  return {{"verdict", r.passed ? "pass" : "fail"},
          {"reason", r.reason},
          {"settling_time_s", Optional(r.settling_time_s)},
          {"impulse_to_settling_Ns", r.impulse_to_settling_Ns},
          {"total_impulse_Ns", r.total_impulse_Ns},
          {"max_position_error_after_settling_m", r.max_position_error_after_settling_m},
          {"max_attitude_error_after_settling_deg", r.max_attitude_error_after_settling_deg}};
}

// Paper 2 Figs. 10 and 11 from both controllers flown from every distance.
int RunBaselineSweep(const Simulate6DofOptions& o, const geom::Layout& layout,
                     const sim::SixDofScenario& scenario, const sim::SixDofOptions& options) {
  const std::vector<double> distances = ParseDistances(*o.baseline_sweep);
  if (o.fail_all || o.controller) {
    throw geom::InputError("--baseline-sweep", "", "no --fail-all or --controller beside it",
                           o.fail_all ? "--fail-all" : "--controller");
  }
  OutputFolder folder(o.out, "--out");
  sim::SixDofScenario swept = scenario;
  std::optional<ReferenceFitRun> fit;
  if (o.fit_reference) {
    fit = FitReference(layout, scenario, options);
    swept.lyapunov = fit->gains;
  }
  Progress progress("simulate-6dof", "runs");
  const std::vector<sim::BaselinePoint> points = sim::sweep_initial_distance(
      layout, swept, distances, options,
      [&](std::size_t done, std::size_t total) { progress.Update(done, total); });
  progress.Finish();

  std::string csv =
      "distance_m,x0_m,y0_m,z0_m,dp_verdict,dp_settling_time_s,dp_impulse_to_settling_Ns,"
      "dp_total_impulse_Ns,lyapunov_verdict,lyapunov_settling_time_s,"
      "lyapunov_impulse_to_settling_Ns,lyapunov_total_impulse_Ns,lyapunov_inadmissible_share,"
      "impulse_ratio\n";
  json rows = json::array();
  render::Series dp_settle{"DP", {}, {}, false, true}, ly_settle{"Lyapunov", {}, {}, true, true};
  render::Series ratio{"Lyapunov / DP impulse", {}, {}, false, true};
  char line[512];
  const auto cell = [](const std::optional<double>& v) {
    char text[32] = "";
    if (v) std::snprintf(text, sizeof text, "%.6g", *v);
    return std::string(text);
  };
  for (const sim::BaselinePoint& p : points) {
    std::snprintf(line, sizeof line,
                  "%.6g,%.6g,%.6g,%.6g,%s,%s,%.6g,%.6g,%s,%s,%.6g,%.6g,%.4f,%s\n", p.distance_m,
                  p.initial_position_m.x(), p.initial_position_m.y(), p.initial_position_m.z(),
                  p.dp.passed ? "pass" : "fail", cell(p.dp.settling_time_s).c_str(),
                  p.dp.impulse_to_settling_Ns, p.dp.total_impulse_Ns,
                  p.lyapunov.passed ? "pass" : "fail", cell(p.lyapunov.settling_time_s).c_str(),
                  p.lyapunov.impulse_to_settling_Ns, p.lyapunov.total_impulse_Ns,
                  p.lyapunov.lyapunov_inadmissible_share, cell(p.impulse_ratio).c_str());
    csv += line;
    json lyapunov = BaselineRunJson(p.lyapunov);
    lyapunov["inadmissible_share"] = p.lyapunov.lyapunov_inadmissible_share;
    rows.push_back(
        {{"distance_m", p.distance_m},
         {"initial_position_m",
          {p.initial_position_m.x(), p.initial_position_m.y(), p.initial_position_m.z()}},
         {"dp", BaselineRunJson(p.dp)},
         {"lyapunov", lyapunov},
         {"impulse_ratio", Optional(p.impulse_ratio)}});
    if (p.dp.settling_time_s) {
      dp_settle.x.push_back(p.distance_m);
      dp_settle.y.push_back(*p.dp.settling_time_s);
    }
    if (p.lyapunov.settling_time_s) {
      ly_settle.x.push_back(p.distance_m);
      ly_settle.y.push_back(*p.lyapunov.settling_time_s);
    }
    if (p.impulse_ratio) {
      ratio.x.push_back(p.distance_m);
      ratio.y.push_back(*p.impulse_ratio);
    }
  }
  render::LineFigure figure{"DP against the Lyapunov baseline by initial distance - " +
                                layout.name + " (paper 2 Figs. 10 and 11)",
                            "initial distance r [m] (rho0 = r x start direction)",
                            {}};
  render::Panel settle{"max settling time [s]", {dp_settle, ly_settle}, std::nullopt, {}};
  if (dp_settle.x.empty() && ly_settle.x.empty()) settle.note = "no run settled";
  render::Panel impulse{"impulse ratio (dashed: 2x)", {ratio}, std::nullopt, {2.0}};
  if (ratio.x.empty()) impulse.note = "no distance where both settled";
  figure.panels = {settle, impulse};
  folder.Add("baseline-sweep.csv", csv);
  folder.Add("baseline-sweep.png", render::line_plot_png(figure));
  folder.Add("scenario.json", sim::six_dof_scenario_to_json(swept).dump(2) + "\n");
  const std::string base = o.out + "/";
  json summary = {
      {"layout", layout.name},
      {"scenario", scenario.name},
      {"distances", rows},
      {"paper",
       {{"impulse_ratio_at_10m", 4.62 / 2.03}, {"claim", "DP at least 2x as fuel-efficient"}}},
      {"files",
       {base + "baseline-sweep.csv", base + "baseline-sweep.png", base + "scenario.json",
        base + "summary.json"}}};
  summary["lyapunov_gains"] = GainsJson(swept.lyapunov);
  summary["fitted_to_dp"] = fit ? FitJson(*fit) : json();
  bool all_passed = true;
  for (const sim::BaselinePoint& p : points)
    all_passed = all_passed && p.dp.passed && p.lyapunov.passed;
  if (CommitWithSummary(folder, summary.dump(2), o.json)) return o.strict && !all_passed ? 1 : 0;
  std::printf(
      "simulate-6dof %s: DP against the Lyapunov baseline (paper 2 section 3.4), %zu "
      "distances\n",
      layout.name.c_str(), points.size());
  if (fit) PrintGains(fit->gains);
  std::printf("  %8s  %-22s  %-22s  %s\n", "r [m]", "DP settling, impulse", "Lyapunov",
              "impulse ratio");
  for (const sim::BaselinePoint& p : points) {
    const auto run = [&](const sim::BaselineRun& r) {
      char text[64];
      if (r.settling_time_s) {
        std::snprintf(text, sizeof text, "%6.1f s, %6.3f N s", *r.settling_time_s,
                      r.impulse_to_settling_Ns);
      } else {
        std::snprintf(text, sizeof text, "never, %6.3f N s", r.impulse_to_settling_Ns);
      }
      return std::string(text);
    };
    std::printf("  %8.3g  %-22s  %-22s  %s\n", p.distance_m, run(p.dp).c_str(),
                run(p.lyapunov).c_str(),
                p.impulse_ratio ? cell(p.impulse_ratio).c_str() : "- (not both settled)");
  }
  std::printf(
      "  (paper 2 Table 4 at r = 10: 2.03 and 4.62 N s, ratio 2.28; impulse to the "
      "settling time + 10 s)\n");
  std::printf(
      "  wrote %s/{baseline-sweep.csv, baseline-sweep.png, scenario.json, "
      "summary.json}\n",
      o.out.c_str());
  return o.strict && !all_passed ? 1 : 0;
}

int Run(const Simulate6DofOptions& o) {
  const geom::Layout layout = o.layout.Load();
  sim::SixDofScenario scenario =
      o.scenario.empty() ? sim::SixDofScenario{} : sim::six_dof_scenario_from_json_file(o.scenario);
  OverrideFailures(layout, o.fail, scenario.failed_ids, scenario.stuck_on_ids,
                   scenario.degraded_ids);
  if (o.duration) scenario.duration_s = *o.duration;
  if (o.w_mf_tries) {
    scenario.w_mf_failure_tries.clear();
    std::stringstream list(*o.w_mf_tries);
    for (std::string item; std::getline(list, item, ',');) {
      char* end = nullptr;
      const double v = std::strtod(item.c_str(), &end);
      if (item.empty() || *end != '\0' || !(v > 0.0 && v <= 1e6)) {
        throw geom::InputError("--w-mf-tries", "",
                               "a comma-separated list of weights in (0, 1e6] (e.g. "
                               "0.93,0.8,0.7,0.6)",
                               *o.w_mf_tries);
      }
      scenario.w_mf_failure_tries.push_back(v);
    }
  }
  if (o.controller) {
    scenario.controller = *o.controller == "lyapunov" ? sim::SixDofController::kLyapunov
                                                      : sim::SixDofController::kDynamicProgramming;
  }
  sim::check_six_dof_scenario(scenario, ScenarioSource(o.scenario));
  sim::six_dof_policy_problems(layout, scenario);  // clear errors before any work or output
  if (o.fail_all && o.fail) {
    throw geom::InputError("--fail-all", "", "no --fail beside it (it flies every subset)",
                           "--fail " + *o.fail);
  }
  if (!o.fail_all) RequireFailAllForSpread(o.spread);
  sim::SixDofOptions options;
  options.policy_cache_dir = o.policy_cache ? *o.policy_cache : sim::default_policy_cache_dir();
  options.threads = o.threads;
  if (o.fit_reference && !o.baseline_sweep &&
      scenario.controller != sim::SixDofController::kLyapunov) {
    throw geom::InputError("--fit-reference", "",
                           "--controller lyapunov or --baseline-sweep beside it", "neither");
  }
  if (o.baseline_sweep) return RunBaselineSweep(o, layout, scenario, options);
  std::optional<ReferenceFitRun> fit;
  if (o.fit_reference) {
    if (o.fail_all) {
      throw geom::InputError("--fit-reference", "", "no --fail-all beside it", "--fail-all");
    }
    fit = FitReference(layout, scenario, options);
    scenario.lyapunov = fit->gains;
  }
  if (o.fail_all) {
    // Every failure subset of at most K thrusters, the runs spread over the cores (each run's
    // policies from the cache, computed once by whichever run needs one first).
    sim::FailureSweepOptions sweep_options;
    sweep_options.max_failures = *o.fail_all;
    Progress progress("simulate-6dof", "runs");
    sweep_options.progress = [&](std::size_t done, std::size_t total) {
      progress.Update(done, total);
    };
    SweepJob job = MakeSweepJob("simulate-6dof", o.layout, o.out, o.json, o.strict);
    job.scenario = sim::six_dof_scenario_to_json(scenario);
    job.text = {"simulate-6dof", "DP policies + enum with W_mf",
                "zero wrench strictly inside (every force and torque direction)", "none"};
    return RunFailureSweep(
        job, layout, o.spread, sweep_options, [&](const sim::FailureSweepOptions& part) {
          sim::FailureSweep sweep =
              sim::fly_every_failure(layout, scenario, part, options, "--fail-all");
          progress.Finish();
          return sweep;
        });
  }
  OutputFolder folder(o.out, "--out");
  Progress policies("DP policies");
  Progress simulation("simulation");
  options.progress = [&](const std::string& what, double f) {
    if (what == "policies") {
      policies.Update(static_cast<uint64_t>(f * 1000), 1000);
    } else {
      policies.Finish();
      simulation.Update(static_cast<uint64_t>(f * 100), 100);
    }
  };
  const sim::SixDofResult r = sim::simulate_six_dof(layout, scenario, options);
  policies.Finish();
  simulation.Finish();

  const SimulationFiles files{SixDofCsv(r), SixDofPngs(r), sim::six_dof_scenario_to_json(scenario)};
  json summary = SixDofSummaryJson(r, SimulationPaths(o.out, files));
  if (fit) {
    summary["fitted_to_dp"] = FitJson(*fit);
    summary["fitted_to_dp"]["impulse_ratio"] =
        fit->dp.impulse_to_settling_Ns > 0
            ? json(r.impulse_to_settling_Ns / fit->dp.impulse_to_settling_Ns)
            : json();
  }
  if (WriteSimulation(folder, files, summary, o.json)) return o.strict && !r.passed ? 1 : 0;
  const std::string failures = FailureSuffix(r.failed_ids, r.stuck_on_ids, r.degraded_ids);
  const bool nominal = failures.empty();
  const bool lyapunov = r.controller == "lyapunov";
  const PaperColumn paper = Table4(r.controller);
  std::printf("simulate-6dof %s: %s, %.1f s%s, %s\n", r.layout.c_str(), r.scenario.c_str(),
              r.duration_s, failures.c_str(),
              lyapunov ? "Lyapunov baseline (paper 2 section 3.4)" : "DP control");
  std::printf("  verdict:            %s - %s\n", r.passed ? "pass" : "fail", r.reason.c_str());
  if (r.settling_time_s) {
    std::printf(
        "  settling time:      %.1f s%s\n", *r.settling_time_s,
        nominal ? (" (paper 2 Table 4, nominal: " + Number(paper.settling_s) + " s)").c_str() : "");
  }
  for (const sim::ChannelSettling& c : r.channels) {
    const bool angle = c.name.rfind("theta", 0) == 0;
    char settled[32] = "never";
    if (c.settling_time_s) std::snprintf(settled, sizeof settled, "at %.1f s", *c.settling_time_s);
    std::printf("    %-7s band %.3g %s, settled %s, final %.3g %s\n", c.name.c_str(), c.band,
                angle ? "deg" : "m", settled, c.final_error, angle ? "deg" : "m");
  }
  std::printf(
      "  total impulse:      %.4g N s over the run, %.4g N s to settling + 10 s%s\n",
      r.total_impulse_Ns, r.impulse_to_settling_Ns,
      nominal ? (" (paper 2 Table 4, nominal: " + Number(paper.impulse_Ns) + " N s)").c_str() : "");
  std::printf("  steady-state error: %.3g cm position, %.3g deg attitude (max after settling)\n",
              100.0 * r.max_position_error_after_settling_m,
              r.max_attitude_error_after_settling_deg);
  std::printf(
      "  late window:        %.3g cm mean, %.3g cm max position; %.3g deg mean, %.3g deg max "
      "attitude (from %.0f s to the end)%s\n",
      100.0 * r.late_position_error_mean_m, 100.0 * r.late_position_error_max_m,
      r.late_attitude_error_mean_deg, r.late_attitude_error_max_deg, r.late_window_start_s,
      nominal ? (" (paper 2 Table 4, nominal: " + Number(paper.position_cm) + " cm, " +
                 Number(paper.attitude_deg) + " deg)")
                    .c_str()
              : "");
  if (lyapunov) {
    std::printf("  inadmissible steps: %.3g %% (no on-off set kept every part of V' <= 0)\n",
                100.0 * r.lyapunov_inadmissible_share);
    if (fit) {
      PrintGains(fit->gains);
      std::printf("  the DP run:         %s, %.4g N s to settling + 10 s; Lyapunov / DP = %.3g\n",
                  fit->dp.settling_time_s
                      ? ("settles at " + Number(*fit->dp.settling_time_s) + " s").c_str()
                      : "never settles",
                  fit->dp.impulse_to_settling_Ns,
                  r.impulse_to_settling_Ns / std::max(fit->dp.impulse_to_settling_Ns, 1e-300));
    }
  } else {
    std::printf("  W_mf switches:      %d\n", r.w_mf_switches);
    if (!r.failed_ids.empty()) {
      std::printf("  W_mf with the failure: %g%s\n", r.w_mf_failure,
                  scenario.w_mf_failure_tries.empty()
                      ? ""
                      : (" (try " + std::to_string(r.w_mf_tries) + " of " +
                         std::to_string(scenario.w_mf_failure_tries.size()) + ")")
                            .c_str());
    }
  }
  for (const sim::PolicyUse& p : r.policies) {
    std::printf("  policy %-20s %s in %.2f s\n", p.name.c_str(), p.loaded ? "loaded" : "computed",
                p.seconds);
  }
  PrintWrote(o.out, files);
  return o.strict && !r.passed ? 1 : 0;
}

}  // namespace

std::string SixDofCsv(const sim::SixDofResult& r) {
  std::ostringstream out;
  out << "time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,q_w,q_x,q_y,q_z,theta1_deg,theta2_deg,theta3_deg,"
         "w1_radps,w2_radps,w3_radps,force_command_x_N,force_command_y_N,force_command_z_N,"
         "torque_command_x_Nm,torque_command_y_Nm,torque_command_z_Nm,force_mean_x_N,force_mean_y_"
         "N,"
         "force_mean_z_N,torque_mean_x_Nm,torque_mean_y_Nm,torque_mean_z_Nm,w_mf,impulse_Ns\n";
  const sim::SixDofHistory& h = r.history;
  char cell[48];
  const auto put = [&](double v) {
    std::snprintf(cell, sizeof cell, ",%.9g", v + 0.0);
    out << cell;
  };
  const auto put3 = [&](const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) put(v[k]);
  };
  for (std::size_t s = 0; s < h.time_s.size(); ++s) {
    std::snprintf(cell, sizeof cell, "%.6f", h.time_s[s]);
    out << cell;
    put3(h.position_m[s]);
    put3(h.velocity_mps[s]);
    for (int k = 0; k < 4; ++k) put(h.q_RB[s][k]);
    put3(h.angles_deg[s]);
    put3(h.rate_radps[s]);
    put3(h.force_command_N[s]);
    put3(h.torque_command_Nm[s]);
    put3(h.force_B_N[s]);
    put3(h.torque_B_Nm[s]);
    put(h.w_mf[s]);
    put(h.impulse_Ns[s]);
    out << "\n";
  }
  return out.str();
}

json SixDofSummaryJson(const sim::SixDofResult& r, const std::vector<std::string>& files) {
  json channels = json::object();
  for (const sim::ChannelSettling& c : r.channels) {
    channels[c.name] = {{"band", c.band},
                        {"settling_time_s", Optional(c.settling_time_s)},
                        {"final_error", c.final_error},
                        {"max_error_after_settling", c.max_error_after_settling}};
  }
  json thrusters = json::array();
  for (const sim::SixDofThrusterUse& t : r.thrusters) {
    thrusters.push_back({{"id", t.id},
                         {"pulses", t.pulses},
                         {"on_time_s", t.on_time_s},
                         {"impulse_Ns", t.impulse_Ns}});
  }
  json policies = json::array();
  for (const sim::PolicyUse& p : r.policies) {
    policies.push_back({{"name", p.name}, {"loaded", p.loaded}, {"seconds", p.seconds}});
  }
  return {{"layout", r.layout},
          {"scenario", r.scenario},
          {"failed", r.failed_ids},
          {"stuck_on", r.stuck_on_ids},
          {"degraded", r.degraded_ids},
          {"duration_s", r.duration_s},
          {"verdict", r.passed ? "pass" : "fail"},
          {"reason", r.reason},
          {"settling_time_s", Optional(r.settling_time_s)},
          {"channels", channels},
          {"total_impulse_Ns", r.total_impulse_Ns},
          {"impulse_to_settling_Ns", r.impulse_to_settling_Ns},
          {"max_position_error_after_settling_m", r.max_position_error_after_settling_m},
          {"max_attitude_error_after_settling_deg", r.max_attitude_error_after_settling_deg},
          {"late_window_start_s", r.late_window_start_s},
          {"late_position_error_mean_m", r.late_position_error_mean_m},
          {"late_position_error_max_m", r.late_position_error_max_m},
          {"late_attitude_error_mean_deg", r.late_attitude_error_mean_deg},
          {"late_attitude_error_max_deg", r.late_attitude_error_max_deg},
          {"final_position_error_m", r.final_position_error_m},
          {"final_attitude_error_deg", r.final_attitude_error_deg},
          {"w_mf_switches", r.w_mf_switches},
          {"w_mf_failure", r.failed_ids.empty() ? json() : json(r.w_mf_failure)},
          {"w_mf_tries", r.w_mf_tries},
          {"controller", r.controller},
          {"lyapunov_inadmissible_share", r.lyapunov_inadmissible_share},
          {"paper",
           {{"settling_time_s", Table4(r.controller).settling_s},
            {"impulse_to_settling_Ns", Table4(r.controller).impulse_Ns},
            {"max_position_error_cm", Table4(r.controller).position_cm},
            {"max_attitude_error_deg", Table4(r.controller).attitude_deg}}},
          {"policies", policies},
          {"thrusters", thrusters},
          {"files", files}};
}

std::vector<std::pair<std::string, std::string>> SixDofPngs(const sim::SixDofResult& r) {
  std::vector<std::pair<std::string, std::string>> out;
  const sim::SixDofHistory& h = r.history;
  const std::vector<double>& t = h.time_s;
  const char* axis[] = {"x", "y", "z"};
  render::LineFigure position{Title(r, "Relative position and velocity (RSW)"), "time [s]", {}};
  for (int k = 0; k < 3; ++k) {
    const double band = r.channels.size() == 6 ? r.channels[k].band : 0.0;
    position.panels.push_back(render::Panel{std::string(axis[k]) + " [m]",
                                            {Component(axis[k], t, h.position_m, k)},
                                            std::nullopt,
                                            {-band, band}});
  }
  render::Panel velocity{"velocity [m/s]", {}, std::nullopt, {}};
  for (int k = 0; k < 3; ++k)
    velocity.series.push_back(Component(std::string("v") + axis[k], t, h.velocity_mps, k));
  position.panels.push_back(velocity);
  out.emplace_back("position.png", render::line_plot_png(position));

  render::LineFigure attitude{
      Title(r, "Attitude relative to RSW (Eq. 16 angles) and rates"), "time [s]", {}};
  for (int k = 0; k < 3; ++k) {
    const double band = r.channels.size() == 6 ? r.channels[3 + k].band : 0.0;
    const std::string name = "theta" + std::to_string(k + 1);
    attitude.panels.push_back(render::Panel{
        name + " [deg]", {Component(name, t, h.angles_deg, k)}, std::nullopt, {-band, band}});
  }
  render::Panel rates{"rate [deg/s]", {}, std::nullopt, {}};
  for (int k = 0; k < 3; ++k) {
    rates.series.push_back(
        Component("w" + std::to_string(k + 1), t, h.rate_radps, k, 180.0 / M_PI));
  }
  attitude.panels.push_back(rates);
  out.emplace_back("attitude.png", render::line_plot_png(attitude));

  render::LineFigure forces{
      Title(r, "Thruster force and torque in the body frame"), "time [s]", {}};
  render::Panel force{"force [N]", {}, std::nullopt, {}},
      torque{"torque [N m]", {}, std::nullopt, {}};
  for (int k = 0; k < 3; ++k) {
    force.series.push_back(
        Component(std::string("F") + axis[k] + " (interval mean)", t, h.force_B_N, k));
    torque.series.push_back(
        Component(std::string("M") + axis[k] + " (interval mean)", t, h.torque_B_Nm, k));
  }
  render::Panel command{"policy force [N]", {}, std::nullopt, {}};
  for (int k = 0; k < 3; ++k)
    command.series.push_back(Component(std::string("F*") + axis[k], t, h.force_command_N, k));
  forces.panels = {force, torque, command};
  out.emplace_back("forces.png", render::line_plot_png(forces));

  render::RasterFigure firings{
      Title(r, "Thruster firings"), "time [s]", 0.0, std::max(r.duration_s, 1e-3), {}};
  for (const sim::SixDofThrusterUse& use : r.thrusters) {
    firings.rows.push_back(render::RasterRow{"thruster " + use.id, use.firings});
  }
  out.emplace_back("firings.png", render::raster_png(firings));

  render::LineFigure weight{Title(r, "Allocator weight W_mf and impulse"), "time [s]", {}};
  weight.panels.push_back(render::Panel{"W_mf", {{"W_mf", t, h.w_mf, false}}, std::nullopt, {}});
  weight.panels.push_back(render::Panel{
      "impulse [N s]", {{"total impulse", t, h.impulse_Ns, false}}, std::nullopt, {}});
  out.emplace_back("w_mf.png", render::line_plot_png(weight));

  // Paper 2 Figs. 16 and 21: the path in two RSW planes.
  render::LineFigure path{Title(r, "Path relative to the target (RSW)"), "x or z [m]", {}};
  render::Series xy{"y against x", {}, {}, false}, zy{"y against z", {}, {}, true};
  for (const Eigen::Vector3d& p : h.position_m) {
    xy.x.push_back(p.x());
    xy.y.push_back(p.y());
    zy.x.push_back(p.z());
    zy.y.push_back(p.y());
  }
  path.panels.push_back(render::Panel{"y [m]", {xy, zy}, std::nullopt, {}});
  path.height_px = 520;
  out.emplace_back("trajectory.png", render::line_plot_png(path));
  return out;
}

void AddSimulate6DofCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<Simulate6DofOptions>();
  CLI::App* command = app.add_subcommand(
      "simulate-6dof",
      "6-DOF failure-tolerant control of a SPHERES-type layout (paper 2): dynamic-programming "
      "policies per channel, enum allocation with W_mf, pulse modulation, coupled translation and "
      "rotation on the ISS orbit; writes a CSV, PNG plots and a pass/fail verdict");
  options->layout.AddTo(*command);
  command
      ->add_option("--scenario", options->scenario,
                   "scenario file (thrustspace-scenario-6dof/1, alloc/sim/README.md); default: "
                   "paper 2's nominal case, rho0 = (-10, 10, 10) m, theta0 = (30, 30, -30) deg")
      ->check(CLI::ExistingFile);
  AddFailOption(command, options->fail, "overrides the scenario (paper 2's u5 is id 4)");
  command
      ->add_option("--duration", options->duration,
                   "simulated time [s] (default 500); longer than the settling hold "
                   "(settling.hold_s, 30 s by default)")
      ->check(CLI::Range(1e-3, 1e5));
  command
      ->add_option("--controller", options->controller,
                   "dp (paper 2's DP policies, default) or lyapunov (its section 3.4 baseline: "
                   "reference models with Table 3's gains, thrusters chosen every 10 ms); "
                   "overrides the scenario's controller")
      ->check(CLI::IsMember({"dp", "lyapunov"}));
  command->add_option("--baseline-sweep", options->baseline_sweep,
                      "R1:R2:STEP: fly DP and the Lyapunov baseline from rho0 = r x the start "
                      "direction for each r (r = 10 is paper 2's nominal start): settling times, "
                      "impulse ratios (paper 2 Figs. 10, 11) in baseline-sweep.csv, .png");
  command->add_flag("--fit-reference", options->fit_reference,
                    "with --controller lyapunov or --baseline-sweep: fit the reference models' "
                    "K1..K4 to the DP run's trajectory first (paper 2's pattern search), instead "
                    "of the scenario's (Table 3's) gains");
  command->add_option("--w-mf-tries", options->w_mf_tries,
                      "W1,W2,...: with a failed thruster, fly with each W_mf in turn until a run "
                      "passes (paper 2 tunes W_mf per failure case; scenario "
                      "w_mf_failure_tries): 0.93,0.8,0.7,0.6 flies all twelve single failures");
  command->add_option("--policy-cache", options->policy_cache,
                      "folder for the cached policies (default $THRUSTSPACE_CACHE_DIR, "
                      "$XDG_CACHE_HOME/thrustspace or ~/.cache/thrustspace; \"\" disables)");
  command
      ->add_option("--fail-all", options->fail_all,
                   "fly every failure subset of at most K thrusters, each beside the static "
                   "verdict of its exact wrench set: fail-all.jsonl, .csv, .png and a summary")
      ->check(CLI::Range(0, 64));
  AddThreadsOption(command, options->threads, "computing the policies");
  AddSweepSpreadOptions(*command, options->spread);
  command->add_option("--out", options->out, "output folder (created; its parent must exist)")
      ->required();
  AddJsonFlag(command, options->json, "the summary as JSON");
  AddStrictFlag(command, options->strict, "the verdict is fail (with --fail-all: any run fails)");
  command->callback([options, &exit_code] { exit_code = Run(*options); });
}

}  // namespace thrustspace::cli
