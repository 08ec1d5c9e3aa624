#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "alloc/sim/scenario.h"
#include "alloc/sim/six_dof.h"
#include "alloc/sim/six_dof_scenario.h"
#include "geom/layout.h"

namespace thrustspace::alloc::sim {

// The closed loop under every failure subset (issue 22): the scenario flown once per subset of at
// most K thrusters off (from failures.at_s, as `simulate --fail`), beside the static audit's
// verdict for the same subset, so that the two can be compared.

// One subset's run and its static verdict.
struct FailureRun {
  std::vector<int> failed;  // layout indices, increasing
  bool passed = false;
  std::string reason;
  std::optional<double> settling_time_s;         // [s]
  double duration_s = 0.0;                       // [s] flown (shorter when it diverged)
  double final_error_deg = 0.0;                  // [deg]
  double max_error_deg = 0.0;                    // [deg]
  double propellant_kg = 0.0;                    // [kg] (simulate)
  double impulse_Ns = 0.0;                       // [N·s] total
  std::optional<double> final_position_error_m;  // [m] simulate-6dof
  // Share of the control steps whose allocation saturated or was infeasible.
  double saturation_fraction = 0.0;
  double max_rate_radps = 0.0;  // [rad/s] peak body rate (simulate)
  // simulate-6dof with a failed thruster: the W_mf flown (the passing one of
  // scenario.w_mf_failure_tries, or the last tried).
  std::optional<double> w_mf_failure;
  // For a run that fails where the static set passes (simulate): what the run shows, computed
  // from it (alloc/sim/README.md: configuration 3's pairs), e.g. "overshoot: the error grew from
  // 27.8 deg to 90.1 deg; peak body rate 0.220 rad/s at 2.5 s ...". Empty otherwise.
  std::string diagnosis;
  // The exact attainable set of the remaining thrusters (geom::exact_subset_record), torque
  // space for `simulate`, wrench space for `simulate-6dof`.
  bool static_active = false;     // zero torque strictly inside (the others cancel any stuck jet)
  double static_radius_Nm = 0.0;  // its inscribed radius
  std::optional<bool> static_covered;  // the required sphere inside it, when one is given
  // The static verdict: covered when a sphere is given, else active.
  bool static_pass() const { return static_covered.value_or(static_active); }
  bool agrees() const { return static_pass() == passed; }
};

// Per number of failures.
struct FailureSweepRow {
  int failures = 0;
  int runs = 0;
  int passed = 0;
  int static_passed = 0;
  int disagreements = 0;  // static and closed-loop verdicts differ
};

struct FailureSweep {
  std::string space = "torque";  // of the static verdicts: torque, or wrench (6-DOF)
  int max_failures = 0;
  std::optional<double> sphere_radius;  // [N·m] the static verdict's sphere
  std::vector<FailureRun> runs;         // by number of failures, then lexicographically by ids
  std::vector<FailureSweepRow> by_failures;
  // The runs of all the subsets, and where `runs` starts among them (a part, when
  // FailureSweepOptions::parts > 1; the table above is then the part's).
  std::size_t total_runs = 0;
  std::size_t first_run = 0;
  int passed = 0;
  int disagreements = 0;
};

struct FailureSweepOptions {
  int max_failures = 1;                 // K: every subset of at most K thrusters
  std::optional<double> sphere_radius;  // for the static verdict (else: zero torque inside)
  int threads = 0;                      // 0: one per core
  // (done, total) after each run, one call at a time, from any worker thread.
  std::function<void(std::size_t, std::size_t)> progress;
  // Only the part-th (0-based) of `parts` consecutive, near-equal parts of the runs in their
  // order: shards and MPI pieces; merge_failure_sweeps joins the parts.
  int part = 0;
  int parts = 1;
};

// The parts of one sweep, in part order, as one sweep (runs concatenated, tables recomputed).
// Throws std::invalid_argument when they do not join up.
FailureSweep merge_failure_sweeps(const std::vector<FailureSweep>& parts);

// The table by number of failures and the totals, from `sweep.runs`.
void tabulate_failure_sweep(FailureSweep& sweep);

// The subsets range over the thrusters the scenario does not already fail (its stuck-on and
// degraded ones stay as it says, in the runs and the static sets; its failures.ids are replaced by
// each subset). Throws geom::InputError as simulate() does, and for K outside [0, thrusters] or
// more than kMaxFailureSweepRuns runs (naming `field`, default "max_failures").
FailureSweep fly_every_failure(const geom::Layout& layout, const Scenario& scenario,
                               const FailureSweepOptions& options,
                               const std::string& field = "FailureSweepOptions::max_failures");
inline constexpr std::size_t kMaxFailureSweepRuns = 100000;

// The same for paper 2's 6-DOF controller (simulate_six_dof): each subset flown for the whole run
// (failures.ids replaced), the static verdict that of the exact wrench set (zero wrench strictly
// inside: every force and torque direction reachable; options.sphere_radius is not used).
// `six_dof` gives the policy cache and the policies' threads.
FailureSweep fly_every_failure(const geom::Layout& layout, const SixDofScenario& scenario,
                               const FailureSweepOptions& options, const SixDofOptions& six_dof,
                               const std::string& field = "FailureSweepOptions::max_failures");

}  // namespace thrustspace::alloc::sim
