#include "alloc/sim/six_dof_scenario.h"

#include <cmath>
#include <cstdio>

#include "geom/input_error.h"
#include "geom/json_reader.h"

namespace thrustspace::alloc::sim {
namespace {

using nlohmann::json;

using geom::require;

void Read(const geom::JsonReader& in, const json& o, const std::string& path, const char* key,
          double& target) {
  if (const auto v = in.OptionalNumber(o, path, key)) target = *v;
}

void Read(const geom::JsonReader& in, const json& o, const std::string& path, const char* key,
          int& target) {
  if (o.contains(key)) target = in.Integer(o.at(key), geom::JsonReader::Join(path, key));
}

void Read(const geom::JsonReader& in, const json& o, const std::string& path, const char* key,
          Eigen::Vector3d& target) {
  if (o.contains(key)) target = in.Vector3(o.at(key), geom::JsonReader::Join(path, key));
}

void Read(const geom::JsonReader& in, const json& o, const char* key, DpChannelSettings& c) {
  if (!o.contains(key)) return;
  const json& v = o.at(key);
  const std::string path = key;
  in.Object(v, path, {"state1_max", "state2_max", "q1", "q2", "r", "horizon_s"});
  Read(in, v, path, "state1_max", c.state1_max);
  Read(in, v, path, "state2_max", c.state2_max);
  Read(in, v, path, "q1", c.q1);
  Read(in, v, path, "q2", c.q2);
  Read(in, v, path, "r", c.r);
  Read(in, v, path, "horizon_s", c.horizon_s);
}

void Check(const DpChannelSettings& c, const std::string& source, const std::string& path) {
  require(c.state1_max > 0.0 && c.state1_max <= 1e6, source, path + ".state1_max",
          "a range in (0, 1e6] [m or deg]", c.state1_max);
  require(c.state2_max > 0.0 && c.state2_max <= 1e6, source, path + ".state2_max",
          "a range in (0, 1e6] [m/s or rad/s]", c.state2_max);
  require(c.q1 >= 0.0 && c.q1 <= 1e12, source, path + ".q1", "a weight in [0, 1e12]", c.q1);
  require(c.q2 >= 0.0 && c.q2 <= 1e12, source, path + ".q2", "a weight in [0, 1e12]", c.q2);
  require(c.r > 0.0 && c.r <= 1e12, source, path + ".r", "a weight in (0, 1e12]", c.r);
  require(c.horizon_s > 0.0 && c.horizon_s <= 1e5, source, path + ".horizon_s",
          "a horizon in (0, 1e5] [s]", c.horizon_s);
}

}  // namespace

void check_six_dof_scenario(const SixDofScenario& s, const std::string& source) {
  require(s.duration_s > 0.0 && s.duration_s <= 1e5, source, "duration_s",
          "a duration in (0, 1e5] [s]", s.duration_s);
  require(s.step_s >= 1e-4 && s.step_s <= 1.0, source, "step_s", "a step in [1e-4, 1] [s]",
          s.step_s);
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
  require(s.smallest_fraction > 0.0 && s.smallest_fraction < 1.0, source, "smallest_fraction",
          "a fraction in (0, 1)", s.smallest_fraction);
  require(s.actions >= 3 && s.actions <= 255, source, "actions", "3 to 255 actions", s.actions);
  Check(s.position, source, "position");
  Check(s.attitude, source, "attitude");
  Check(s.failed_position, source, "failed_position");
  Check(s.failed_attitude, source, "failed_attitude");
  for (const auto& [v, field] :
       {std::pair{s.w_mf, "w_mf"}, std::pair{s.w_mf_failure, "w_mf_failure"},
        std::pair{s.w_mf_suspend, "w_mf_suspend"}, std::pair{s.w_mf_hold, "w_mf_hold"}}) {
    require(v > 0.0 && v <= 1e6, source, field, "a weight in (0, 1e6]", v);
  }
  require(s.hold_distance_m >= 0.0 && s.hold_distance_m <= 1e4, source, "hold_distance_m",
          "a distance in [0, 1e4] [m]", s.hold_distance_m);
  require(s.switch_margin_m >= 0.0 && s.switch_margin_m <= 1e4, source, "switch_margin_m",
          "a distance in [0, 1e4] [m]", s.switch_margin_m);
  for (int k = 0; k < 3; ++k) {
    const std::string i = "[" + std::to_string(k) + "]";
    require(std::abs(s.initial_position_m[k]) <= 1e4, source, "initial_position_m" + i,
            "a position within 1e4 m", s.initial_position_m[k]);
    require(std::abs(s.initial_velocity_mps[k]) <= 100.0, source, "initial_velocity_mps" + i,
            "a velocity within 100 m/s", s.initial_velocity_mps[k]);
    require(std::abs(s.initial_angles_deg[k]) <= 180.0, source, "initial_angles_deg" + i,
            "an Eq. 16 angle within 180 deg", s.initial_angles_deg[k]);
    require(std::abs(s.initial_rate_radps[k]) <= 10.0, source, "initial_rate_radps" + i,
            "a rate within 10 rad/s", s.initial_rate_radps[k]);
  }
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) sum += std::pow(std::sin(s.initial_angles_deg[k] * M_PI / 360.0), 2);
  require(sum <= 1.0, source, "initial_angles_deg",
          "Eq. 16 angles of a rotation (sum of sin^2(theta_i / 2) <= 1)", sum);
  const OrbitalElements& o = s.orbit;
  require(o.semi_major_axis_m > 6.0e6 && o.semi_major_axis_m < 1e9, source,
          "orbit.semi_major_axis_m", "a semi-major axis in (6e6, 1e9) m", o.semi_major_axis_m);
  require(o.eccentricity >= 0.0 && o.eccentricity < 0.9, source, "orbit.eccentricity",
          "an eccentricity in [0, 0.9)", o.eccentricity);
  require(o.semi_major_axis_m * (1.0 - o.eccentricity) > 6.4e6, source, "orbit.eccentricity",
          "a perigee above the Earth's surface (a (1 - e) > 6.4e6 m)", o.eccentricity);
  for (const auto& [v, field] :
       {std::pair{o.inclination_deg, "orbit.inclination_deg"},
        std::pair{o.raan_deg, "orbit.raan_deg"},
        std::pair{o.argument_of_perigee_deg, "orbit.argument_of_perigee_deg"},
        std::pair{o.true_anomaly_deg, "orbit.true_anomaly_deg"}}) {
    require(std::abs(v) <= 360.0, source, field, "an angle within 360 deg", v);
  }
  const SettlingRule& r = s.settling;
  require(r.fraction > 0.0 && r.fraction < 1.0, source, "settling.fraction", "a fraction in (0, 1)",
          r.fraction);
  require(r.position_floor_m > 0.0, source, "settling.position_floor_m", "a band > 0 [m]",
          r.position_floor_m);
  require(r.attitude_floor_deg > 0.0, source, "settling.attitude_floor_deg", "a band > 0 [deg]",
          r.attitude_floor_deg);
  require(r.hold_s >= 0.0 && r.hold_s < s.duration_s, source, "settling.hold_s",
          "a time in [0, duration_s) [s], shorter than the run (duration_s = " +
              geom::format_number(s.duration_s) +
              " s): a run shorter than the settling hold cannot settle; lengthen the run or "
              "shorten settling.hold_s",
          r.hold_s);
  require(r.divergence_distance_m > 0.0, source, "settling.divergence_distance_m",
          "a distance > 0 [m]", r.divergence_distance_m);
  require(r.divergence_rate_radps > 0.0, source, "settling.divergence_rate_radps",
          "a rate > 0 [rad/s]", r.divergence_rate_radps);
}

SixDofScenario six_dof_scenario_from_json_text(const std::string& text, const std::string& source) {
  const geom::JsonReader in(source);
  const json root = geom::parse_json(text, source);
  in.Object(root, "",
            {"format",
             "name",
             "description",
             "initial_position_m",
             "initial_velocity_mps",
             "initial_angles_deg",
             "initial_rate_radps",
             "duration_s",
             "step_s",
             "control_period_s",
             "firing_window_s",
             "output_interval_s",
             "orbit",
             "grid_points",
             "smallest_fraction",
             "actions",
             "position",
             "attitude",
             "failed_position",
             "failed_attitude",
             "failures",
             "w_mf",
             "w_mf_failure",
             "w_mf_suspend",
             "switch_margin_m",
             "w_mf_hold",
             "hold_distance_m",
             "settling",
             "control",
             "attitude_error"});
  if (!root.contains("format")) {
    in.Fail("format", std::string("\"") + kSixDofScenarioFormat + "\"", "nothing");
  }
  if (in.String(root.at("format"), "format") != kSixDofScenarioFormat) {
    in.Fail("format", std::string("\"") + kSixDofScenarioFormat + "\"",
            geom::describe_json(root.at("format")));
  }
  SixDofScenario s;
  if (root.contains("name")) s.name = in.String(root.at("name"), "name");
  if (root.contains("description")) in.String(root.at("description"), "description");
  Read(in, root, "", "initial_position_m", s.initial_position_m);
  Read(in, root, "", "initial_velocity_mps", s.initial_velocity_mps);
  Read(in, root, "", "initial_angles_deg", s.initial_angles_deg);
  Read(in, root, "", "initial_rate_radps", s.initial_rate_radps);
  Read(in, root, "", "duration_s", s.duration_s);
  Read(in, root, "", "step_s", s.step_s);
  Read(in, root, "", "control_period_s", s.control_period_s);
  Read(in, root, "", "firing_window_s", s.firing_window_s);
  Read(in, root, "", "output_interval_s", s.output_interval_s);
  Read(in, root, "", "grid_points", s.grid_points);
  Read(in, root, "", "smallest_fraction", s.smallest_fraction);
  Read(in, root, "", "actions", s.actions);
  Read(in, root, "", "w_mf", s.w_mf);
  Read(in, root, "", "w_mf_failure", s.w_mf_failure);
  Read(in, root, "", "w_mf_suspend", s.w_mf_suspend);
  Read(in, root, "", "switch_margin_m", s.switch_margin_m);
  Read(in, root, "", "w_mf_hold", s.w_mf_hold);
  Read(in, root, "", "hold_distance_m", s.hold_distance_m);
  Read(in, root, "position", s.position);
  Read(in, root, "attitude", s.attitude);
  Read(in, root, "failed_position", s.failed_position);
  Read(in, root, "failed_attitude", s.failed_attitude);
  if (root.contains("control")) s.control = in.Boolean(root.at("control"), "control");
  if (root.contains("attitude_error")) {
    const std::string e = in.String(root.at("attitude_error"), "attitude_error");
    if (e == "2sin(theta/2)") {
      s.attitude_error = AngleError::kHalfAngleSine;
    } else if (e == "sin(theta)") {
      s.attitude_error = AngleError::kSine;
    } else {
      in.Fail("attitude_error", "\"2sin(theta/2)\" or \"sin(theta)\" (Eq. 18 as printed)",
              "\"" + e + "\"");
    }
  }
  if (root.contains("orbit")) {
    const json& o = root.at("orbit");
    in.Object(o, "orbit",
              {"semi_major_axis_m", "eccentricity", "inclination_deg", "raan_deg",
               "argument_of_perigee_deg", "true_anomaly_deg"});
    Read(in, o, "orbit", "semi_major_axis_m", s.orbit.semi_major_axis_m);
    Read(in, o, "orbit", "eccentricity", s.orbit.eccentricity);
    Read(in, o, "orbit", "inclination_deg", s.orbit.inclination_deg);
    Read(in, o, "orbit", "raan_deg", s.orbit.raan_deg);
    Read(in, o, "orbit", "argument_of_perigee_deg", s.orbit.argument_of_perigee_deg);
    Read(in, o, "orbit", "true_anomaly_deg", s.orbit.true_anomaly_deg);
  }
  if (root.contains("failures")) {
    const json& f = root.at("failures");
    in.Object(f, "failures", {"ids"});
    if (f.contains("ids")) s.failed_ids = in.Strings(f.at("ids"), "failures.ids", "thruster ids");
  }
  if (root.contains("settling")) {
    const json& v = root.at("settling");
    in.Object(v, "settling",
              {"fraction", "position_floor_m", "attitude_floor_deg", "hold_s",
               "divergence_distance_m", "divergence_rate_radps"});
    Read(in, v, "settling", "fraction", s.settling.fraction);
    Read(in, v, "settling", "position_floor_m", s.settling.position_floor_m);
    Read(in, v, "settling", "attitude_floor_deg", s.settling.attitude_floor_deg);
    Read(in, v, "settling", "hold_s", s.settling.hold_s);
    Read(in, v, "settling", "divergence_distance_m", s.settling.divergence_distance_m);
    Read(in, v, "settling", "divergence_rate_radps", s.settling.divergence_rate_radps);
  }
  check_six_dof_scenario(s, source);
  return s;
}

SixDofScenario six_dof_scenario_from_json_file(const std::string& path) {
  return six_dof_scenario_from_json_text(geom::read_text_file(path), path);
}

}  // namespace thrustspace::alloc::sim
