#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "alloc/sim/six_dof.h"
#include "geom/layout.h"

namespace thrustspace::alloc::sim {

// One controller's run of the sweep (the parts of SixDofResult the comparison reads).
struct BaselineRun {
  bool passed = false;
  std::string reason;
  std::optional<double> settling_time_s;  // [s] the latest channel's
  double impulse_to_settling_Ns = 0.0;    // [N·s] to 10 s after it (the whole run if unsettled)
  double total_impulse_Ns = 0.0;          // [N·s]
  double max_position_error_after_settling_m = 0.0;
  double max_attitude_error_after_settling_deg = 0.0;
  double lyapunov_inadmissible_share = 0.0;
};

struct BaselinePoint {
  double distance_m = 0.0;             // r
  Eigen::Vector3d initial_position_m;  // rho0(r)
  BaselineRun dp, lyapunov;
  // Lyapunov's impulse to its settling + 10 s over DP's to its own (paper 2 Fig. 11), when both
  // settled.
  std::optional<double> impulse_ratio;
};

// Table 3's way: the reference models' gains fitted to a DP run's trajectory, axis by axis
// (fit_reference_axis from the gains of `start` over the whole history: x, y, z of rho in RSW for
// K1, K2; the MRPs of q_RB for K3, K4), the weights kept. `rms` (if given) receives the six fits'
// residuals (m, m, m, then MRP units). Throws std::invalid_argument for a history of fewer than two
// rows.
LyapunovGains fit_lyapunov_gains(const SixDofResult& dp, const LyapunovGains& start, double step_s,
                                 std::vector<double>* rms = nullptr);

// Paper 2 Figs. 10 and 11: both controllers flown from rho0(r) = r rho0 / max_i |rho0_i| (the
// scenario's start direction, so that r = 10 is the nominal (-10, 10, 10) m; the paper prints
// [r r r]^T) for each distance, the rest of the scenario as given (its controller field aside).
// The DP policies are the same for every r: the first DP run computes them into the cache (a
// temporary folder when six_dof.policy_cache_dir is empty), then the runs spread over
// six_dof.threads cores. progress receives (runs done, runs). Throws geom::InputError (field
// "distances") for an empty list, a distance outside (0, 1e4] m, or a scenario with failures.
std::vector<BaselinePoint> sweep_initial_distance(
    const geom::Layout& layout, const SixDofScenario& scenario,
    const std::vector<double>& distances, const SixDofOptions& six_dof,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace thrustspace::alloc::sim
