#include "alloc/sim/failure_sweep.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "alloc/allocator.h"
#include "alloc/sim/internal/failed_thrusters.h"
#include "alloc/sim/simulation.h"
#include "alloc/sim/six_dof.h"
#include "geom/audit.h"
#include "geom/failure_events.h"
#include "geom/input_error.h"
#include "geom/parallel.h"

namespace thrustspace::alloc::sim {
namespace {

// What a run that fails beside a passing static set shows: whether the error overshot its
// initial value (the body turning past the target faster than the remaining thrusters brake), the
// peak body rate and when, and how often the allocator could not give the command.
std::string Diagnosis(const SimulationResult& r, double saturation_fraction, const PdGains& gains) {
  const TimeHistory& h = r.history;
  if (h.time_s.empty()) return "";
  const double initial = h.error_deg.front();
  double peak = 0.0, peak_t = 0.0;
  for (std::size_t k = 0; k < h.time_s.size(); ++k) {
    const double rate = h.omega_radps[k].norm();
    if (rate > peak) {
      peak = rate;
      peak_t = h.time_s[k];
    }
  }
  const double saturated = 100.0 * saturation_fraction;
  char text[400];
  if (r.max_error_deg > initial + 1e-6) {
    std::snprintf(text, sizeof text,
                  "overshoot: the error grew from %.1f deg to %.1f deg; peak body rate %.3g rad/s "
                  "at %.1f s, the command saturated in %.0f %% of the steps%s",
                  initial, r.max_error_deg, peak, peak_t, saturated,
                  gains.max_rate_radps ? ""
                                       : " (the PD law's rate is not limited: a commanded-rate "
                                         "limit stops the build-up, gains.max_rate_radps)");
  } else {
    std::snprintf(text, sizeof text,
                  "no overshoot (largest error %.1f deg, the initial one): it never settled in "
                  "the band; peak body rate %.3g rad/s, the command saturated in %.0f %% of the "
                  "steps",
                  r.max_error_deg, peak, saturated);
  }
  return text;
}

// Every subset of at most k of `candidates`, by size, then lexicographically.
std::vector<std::vector<int>> Subsets(const std::vector<int>& candidates, int k) {
  std::vector<std::vector<int>> out{{}};
  const int m = static_cast<int>(candidates.size());
  for (int size = 1; size <= k; ++size) {
    std::vector<int> pick(size);
    for (int i = 0; i < size; ++i) pick[i] = i;
    while (true) {
      std::vector<int> subset;
      for (int i : pick) subset.push_back(candidates[i]);
      out.push_back(subset);
      int i = size - 1;
      while (i >= 0 && pick[i] == m - size + i) --i;
      if (i < 0) break;
      ++pick[i];
      for (int j = i + 1; j < size; ++j) pick[j] = pick[j - 1] + 1;
    }
  }
  return out;
}

// The subsets of at most `max_failures` of `candidates`, after the checks on their number.
std::vector<std::vector<int>> CheckedSubsets(const std::vector<int>& candidates, int max_failures,
                                             const std::string& field) {
  const int m = static_cast<int>(candidates.size());
  geom::require(max_failures >= 0 && max_failures <= m, field, "",
                "a number of failures in [0, " + std::to_string(m) + "]", max_failures);
  const double total = geom::audit_work_estimate(m, max_failures).subsets;
  geom::require(
      total <= double(kMaxFailureSweepRuns), field, "",
      "at most " + std::to_string(kMaxFailureSweepRuns) + " runs (one per subset): fewer failures",
      max_failures);
  return Subsets(candidates, max_failures);
}

// The thrusters a sweep may fail: those the scenario leaves working.
std::vector<int> Candidates(const geom::Layout& layout, const internal::ScenarioFailures& fixed) {
  geom::require(layout.size() <= geom::kMaxAuditThrusters, layout.source, "thrusters",
                "at most " + std::to_string(geom::kMaxAuditThrusters) +
                    " thrusters for a closed-loop failure sweep (static verdicts per subset)",
                layout.size());
  std::vector<int> out;
  for (int i = 0; i < layout.size(); ++i) {
    const auto listed = [i](const std::vector<int>& list) {
      return std::find(list.begin(), list.end(), i) != list.end();
    };
    if (!listed(fixed.stuck_on) && !listed(fixed.degraded)) out.push_back(i);
  }
  return out;
}

// Runs `fly(subset, run)` for every subset on the workers, then the table by size.
FailureSweep Sweep(const std::vector<std::vector<int>>& all, const FailureSweepOptions& options,
                   const std::function<void(const std::vector<int>&, FailureRun&)>& fly) {
  geom::require(options.parts >= 1 && options.part >= 0 && options.part < options.parts,
                "FailureSweepOptions::part", "", "a part in [0, parts)", options.part);
  FailureSweep out;
  out.max_failures = options.max_failures;
  out.sphere_radius = options.sphere_radius;
  out.total_runs = all.size();
  const auto [first, end] = geom::audit_shard_range(all.size(), options.part, options.parts);
  out.first_run = first;
  const std::vector<std::vector<int>> subsets(
      all.begin() + static_cast<std::ptrdiff_t>(out.first_run),
      all.begin() + static_cast<std::ptrdiff_t>(end));
  out.runs.resize(subsets.size());
  geom::parallel_for(
      subsets.size(), options.threads,
      [&](std::size_t s) {
        out.runs[s].failed = subsets[s];
        fly(subsets[s], out.runs[s]);
      },
      options.progress, nullptr, release_thread_lp_environment);
  tabulate_failure_sweep(out);
  return out;
}

void StaticVerdict(const geom::Layout& layout, const geom::AuditOptions& audit,
                   const std::vector<int>& failed, FailureRun& run) {
  uint64_t mask = 0;
  for (int i : failed) mask |= uint64_t{1} << i;
  const geom::SubsetRecord record = geom::exact_subset_record(layout, audit, mask);
  run.static_active = record.active;
  run.static_radius_Nm = record.inscribed_radius;
  run.static_covered = record.covered;
}

std::vector<std::string> Ids(const geom::Layout& layout, const std::vector<int>& indices) {
  std::vector<std::string> out;
  for (int i : indices) out.push_back(layout.thrusters[i].id);
  return out;
}

}  // namespace

void tabulate_failure_sweep(FailureSweep& sweep) {
  sweep.by_failures.assign(static_cast<std::size_t>(sweep.max_failures + 1), FailureSweepRow{});
  for (int k = 0; k <= sweep.max_failures; ++k) sweep.by_failures[k].failures = k;
  sweep.passed = 0;
  sweep.disagreements = 0;
  for (const FailureRun& run : sweep.runs) {
    FailureSweepRow& row = sweep.by_failures.at(run.failed.size());
    ++row.runs;
    row.passed += run.passed ? 1 : 0;
    row.static_passed += run.static_pass() ? 1 : 0;
    row.disagreements += run.agrees() ? 0 : 1;
    sweep.passed += run.passed ? 1 : 0;
    sweep.disagreements += run.agrees() ? 0 : 1;
  }
}

FailureSweep merge_failure_sweeps(const std::vector<FailureSweep>& parts) {
  if (parts.empty()) throw std::invalid_argument("merge_failure_sweeps: no parts");
  FailureSweep out = parts.front();
  out.runs.clear();
  out.first_run = 0;
  for (const FailureSweep& part : parts) {
    if (part.first_run != out.runs.size() || part.total_runs != out.total_runs ||
        part.max_failures != out.max_failures || part.space != out.space) {
      throw std::invalid_argument(
          "merge_failure_sweeps: parts of different sweeps or out of order");
    }
    out.runs.insert(out.runs.end(), part.runs.begin(), part.runs.end());
  }
  if (out.runs.size() != out.total_runs)
    throw std::invalid_argument("merge_failure_sweeps: runs missing");
  tabulate_failure_sweep(out);
  return out;
}

FailureSweep fly_every_failure(const geom::Layout& layout, const Scenario& scenario,
                               const FailureSweepOptions& options, const std::string& field) {
  check_scenario(scenario, "scenario");
  const internal::ScenarioFailures fixed =
      internal::scenario_failures(layout, {}, scenario.stuck_on_ids, scenario.degraded_ids);
  const std::vector<std::vector<int>> subsets =
      CheckedSubsets(Candidates(layout, fixed), options.max_failures, field);
  // Clear errors (inertia, isp, allocator) before any thread starts: the nominal run's checks.
  Scenario probe = scenario;
  probe.failed_ids.clear();
  probe.duration_s = probe.step_s;
  simulate(layout, probe);
  // The static side: the layout as the scenario leaves it (degraded bounds, stuck jets held on).
  const geom::Layout static_layout = geom::degraded_layout(layout, fixed.degraded);
  geom::AuditOptions audit;
  audit.sphere_radius = options.sphere_radius;
  audit.stuck_on = fixed.stuck_on;
  FailureSweep out = Sweep(subsets, options, [&](const std::vector<int>& failed, FailureRun& run) {
    Scenario flown = scenario;
    flown.failed_ids = Ids(layout, failed);
    const SimulationResult r = simulate(layout, flown);
    run.passed = r.passed;
    run.reason = r.reason;
    run.settling_time_s = r.settling_time_s;
    run.duration_s = r.duration_s;
    run.final_error_deg = r.final_error_deg;
    run.max_error_deg = r.max_error_deg;
    run.propellant_kg = r.propellant_kg;
    run.impulse_Ns = r.total_impulse_Ns;
    const int allocations =
        r.allocations_exact + r.allocations_saturated + r.allocations_infeasible;
    run.saturation_fraction =
        allocations ? double(r.allocations_saturated + r.allocations_infeasible) / allocations
                    : 0.0;
    run.max_rate_radps = r.max_rate_radps;
    StaticVerdict(static_layout, audit, failed, run);
    if (run.static_pass() && !run.passed)
      run.diagnosis = Diagnosis(r, run.saturation_fraction, scenario.gains);
  });
  return out;
}

FailureSweep fly_every_failure(const geom::Layout& layout, const SixDofScenario& scenario,
                               const FailureSweepOptions& options, const SixDofOptions& six_dof,
                               const std::string& field) {
  check_six_dof_scenario(scenario, "scenario");
  const internal::ScenarioFailures fixed =
      internal::scenario_failures(layout, {}, scenario.stuck_on_ids, scenario.degraded_ids);
  const std::vector<std::vector<int>> subsets =
      CheckedSubsets(Candidates(layout, fixed), options.max_failures, field);
  six_dof_policy_problems(layout, scenario);  // not SPHERES-type, no mass: before any thread
  if (scenario.controller == SixDofController::kLyapunov && options.max_failures > 0) {
    throw geom::InputError(field, "",
                           "0 with the lyapunov controller (it flies no failed thruster: paper 2 "
                           "section 3.4); the dp controller for failure subsets",
                           std::to_string(options.max_failures));
  }
  const geom::Layout static_layout = geom::degraded_layout(layout, fixed.degraded);
  geom::AuditOptions audit;
  audit.space = geom::Space::kWrench;
  audit.stuck_on = fixed.stuck_on;
  SixDofOptions quiet = six_dof;
  quiet.progress = nullptr;
  FailureSweepOptions unsized = options;
  unsized.sphere_radius.reset();
  FailureSweep out = Sweep(subsets, unsized, [&](const std::vector<int>& failed, FailureRun& run) {
    SixDofScenario flown = scenario;
    flown.failed_ids = Ids(layout, failed);
    const SixDofResult r = simulate_six_dof(layout, flown, quiet);
    run.passed = r.passed;
    run.reason = r.reason;
    run.settling_time_s = r.settling_time_s;
    run.duration_s = r.duration_s;
    run.final_error_deg = r.final_attitude_error_deg;
    run.final_position_error_m = r.final_position_error_m;
    if (!failed.empty()) run.w_mf_failure = r.w_mf_failure;
    run.impulse_Ns = r.total_impulse_Ns;
    StaticVerdict(static_layout, audit, failed, run);
  });
  out.space = "wrench";
  return out;
}

}  // namespace thrustspace::alloc::sim
