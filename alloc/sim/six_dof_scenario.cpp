#include "alloc/sim/six_dof_scenario.h"

#include <cmath>
#include <cstdio>

#include "geom/input_error.h"
#include "geom/json_fields.h"
#include "geom/json_reader.h"

namespace thrustspace::alloc::sim {
namespace {

using geom::Range;
using geom::require;

template <class Archive>
void Fields(Archive& a, DpChannelSettings& c) {
  a("state1_max", c.state1_max, Range::AboveUpTo(0.0, 1e6, "a range in (0, 1e6] [m or deg]"));
  a("state2_max", c.state2_max, Range::AboveUpTo(0.0, 1e6, "a range in (0, 1e6] [m/s or rad/s]"));
  a("q1", c.q1, Range::Closed(0.0, 1e12, "a weight in [0, 1e12]"));
  a("q2", c.q2, Range::Closed(0.0, 1e12, "a weight in [0, 1e12]"));
  a("r", c.r, Range::AboveUpTo(0.0, 1e12, "a weight in (0, 1e12]"));
  a("horizon_s", c.horizon_s, Range::AboveUpTo(0.0, 1e5, "a horizon in (0, 1e5] [s]"));
}

// The one field list of a 6-DOF scenario file (alloc/sim/README.md): read, written and
// range-checked from here. Checks relating two fields are in check_six_dof_scenario.
template <class Archive>
void Fields(Archive& a, SixDofScenario& s) {
  a("name", s.name);
  a("description", s.description);
  a("initial_position_m", s.initial_position_m,
    Range::Closed(-1e4, 1e4, "a position within 1e4 m"));
  a("initial_velocity_mps", s.initial_velocity_mps,
    Range::Closed(-100.0, 100.0, "a velocity within 100 m/s"));
  a("initial_angles_deg", s.initial_angles_deg,
    Range::Closed(-180.0, 180.0, "an Eq. 16 angle within 180 deg"));
  a("initial_rate_radps", s.initial_rate_radps,
    Range::Closed(-10.0, 10.0, "a rate within 10 rad/s"));
  a("duration_s", s.duration_s, Range::AboveUpTo(0.0, 1e5, "a duration in (0, 1e5] [s]"));
  a("step_s", s.step_s, Range::Closed(1e-4, 1.0, "a step in [1e-4, 1] [s]"));
  a("control_period_s", s.control_period_s);
  a("firing_window_s", s.firing_window_s);
  a("output_interval_s", s.output_interval_s);
  a.Group("orbit", [&](auto& o) {
    o("semi_major_axis_m", s.orbit.semi_major_axis_m,
      Range::Open(6.0e6, 1e9, "a semi-major axis in (6e6, 1e9) m"));
    o("eccentricity", s.orbit.eccentricity,
      Range::AtLeastBelow(0.0, 0.9, "an eccentricity in [0, 0.9)"));
    const Range angle = Range::Closed(-360.0, 360.0, "an angle within 360 deg");
    o("inclination_deg", s.orbit.inclination_deg, angle);
    o("raan_deg", s.orbit.raan_deg, angle);
    o("argument_of_perigee_deg", s.orbit.argument_of_perigee_deg, angle);
    o("true_anomaly_deg", s.orbit.true_anomaly_deg, angle);
  });
  a("grid_points", s.grid_points);
  a("smallest_fraction", s.smallest_fraction, Range::Open(0.0, 1.0, "a fraction in (0, 1)"));
  a("actions", s.actions, Range::Closed(3, 255, "3 to 255 actions"));
  // (A plain pair, not a structured binding: clang 14 cannot capture one in a lambda.)
  for (const std::pair<const char*, DpChannelSettings*>& channel :
       {std::pair<const char*, DpChannelSettings*>{"position", &s.position},
        {"attitude", &s.attitude},
        {"failed_position", &s.failed_position},
        {"failed_attitude", &s.failed_attitude}}) {
    DpChannelSettings* settings = channel.second;
    a.Group(channel.first, [&](auto& g) { Fields(g, *settings); });
  }
  a.Group("failures", [&](auto& f) {
    f("ids", s.failed_ids, "thruster ids");
    f("stuck_on_ids", s.stuck_on_ids, "thruster ids");
    f("degraded_ids", s.degraded_ids, "thruster ids");
  });
  const Range weight = Range::AboveUpTo(0.0, 1e6, "a weight in (0, 1e6]");
  const Range distance = Range::Closed(0.0, 1e4, "a distance in [0, 1e4] [m]");
  a("w_mf", s.w_mf, weight);
  a("w_mf_failure", s.w_mf_failure, weight);
  a("w_mf_failure_tries", s.w_mf_failure_tries, weight);
  a("w_mf_suspend", s.w_mf_suspend, weight);
  a("switch_margin_m", s.switch_margin_m, distance);
  a("w_mf_hold", s.w_mf_hold, weight);
  a("hold_distance_m", s.hold_distance_m, distance);
  a.Group("settling", [&](auto& g) {
    SettlingRule& r = s.settling;
    g("fraction", r.fraction, Range::Open(0.0, 1.0, "a fraction in (0, 1)"));
    g("position_floor_m", r.position_floor_m, Range::Above(0.0, "a band > 0 [m]"));
    g("attitude_floor_deg", r.attitude_floor_deg, Range::Above(0.0, "a band > 0 [deg]"));
    g("hold_s", r.hold_s);
    g("divergence_distance_m", r.divergence_distance_m, Range::Above(0.0, "a distance > 0 [m]"));
    g("divergence_rate_radps", r.divergence_rate_radps, Range::Above(0.0, "a rate > 0 [rad/s]"));
  });
  a.Choice("controller", s.controller,
           geom::ChoiceNames<SixDofController>{{"dp", SixDofController::kDynamicProgramming},
                                               {"lyapunov", SixDofController::kLyapunov}},
           "(paper 2's DP control, or its section 3.4 baseline)");
  a.Group("lyapunov", [&](auto& g) {
    LyapunovGains& k = s.lyapunov;
    const Range gain = Range::AboveUpTo(0.0, 1e4, "a gain in (0, 1e4]");
    g("k1", k.k1, gain);
    g("k2", k.k2, gain);
    g("k3", k.k3, gain);
    g("k4", k.k4, gain);
    const Range weight = Range::AboveUpTo(0.0, 1e12, "a weight in (0, 1e12]");
    g("position_weight", k.position_weight, weight);
    g("attitude_weight", k.attitude_weight, weight);
  });
  a("control", s.control);
  a.Choice("attitude_error", s.attitude_error,
           geom::ChoiceNames<AngleError>{{"2sin(theta/2)", AngleError::kHalfAngleSine},
                                         {"sin(theta)", AngleError::kSine}},
           "(Eq. 18 as printed)");
}

}  // namespace

void check_six_dof_scenario(const SixDofScenario& scenario, const std::string& source) {
  SixDofScenario s = scenario;  // the field list takes a mutable struct; the checker only reads
  geom::JsonFieldChecker checker(source);
  Fields(checker, s);
  require(s.duration_s / s.step_s <= 1e7, source, "duration_s",
          "at most 1e7 steps of step_s (a longer run would take hours)", s.duration_s);
  const double periods = s.control_period_s / s.step_s;
  require(s.control_period_s >= s.step_s && std::abs(periods - std::round(periods)) < 1e-9, source,
          "control_period_s", "a whole number of steps [s]", s.control_period_s);
  const double window = s.firing_window_s / s.step_s;
  require(s.firing_window_s >= s.step_s && s.firing_window_s <= s.control_period_s &&
              std::abs(window - std::round(window)) < 1e-9 && window <= 200,
          source, "firing_window_s", "1 to 200 whole steps within control_period_s [s]",
          s.firing_window_s);
  require(s.output_interval_s >= s.step_s, source, "output_interval_s", "an interval >= step_s [s]",
          s.output_interval_s);
  require(s.grid_points >= 4 && s.grid_points <= 4000 && s.grid_points % 2 == 0, source,
          "grid_points", "an even number in [4, 4000]", s.grid_points);
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) sum += std::pow(std::sin(s.initial_angles_deg[k] * M_PI / 360.0), 2);
  require(sum <= 1.0, source, "initial_angles_deg",
          "Eq. 16 angles of a rotation (sum of sin^2(theta_i / 2) <= 1)", sum);
  const OrbitalElements& o = s.orbit;
  require(o.semi_major_axis_m * (1.0 - o.eccentricity) > 6.4e6, source, "orbit.eccentricity",
          "a perigee above the Earth's surface (a (1 - e) > 6.4e6 m)", o.eccentricity);
  const SettlingRule& r = s.settling;
  require(r.hold_s >= 0.0 && r.hold_s < s.duration_s, source, "settling.hold_s",
          "a time in [0, duration_s) [s], shorter than the run (duration_s = " +
              geom::format_number(s.duration_s) +
              " s): a run shorter than the settling hold cannot settle; lengthen the run or "
              "shorten settling.hold_s",
          r.hold_s);
}

SixDofScenario six_dof_scenario_from_json_text(const std::string& text, const std::string& source) {
  const geom::JsonReader in(source);
  const nlohmann::json root = geom::parse_json(text, source);
  in.Format(root, kSixDofScenarioFormat);
  SixDofScenario s;
  geom::JsonFieldReader reader(in, root, "");
  reader.Read([&](auto& a) { Fields(a, s); }, {"format"});
  check_six_dof_scenario(s, source);
  return s;
}

SixDofScenario six_dof_scenario_from_json_file(const std::string& path) {
  return six_dof_scenario_from_json_text(geom::read_text_file(path), path);
}

nlohmann::json six_dof_scenario_to_json(const SixDofScenario& scenario) {
  SixDofScenario s = scenario;
  geom::JsonFieldWriter writer;
  writer.out["format"] = kSixDofScenarioFormat;
  Fields(writer, s);
  return writer.out;
}

}  // namespace thrustspace::alloc::sim
