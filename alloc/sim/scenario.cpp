#include "alloc/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "alloc/allocator.h"
#include "geom/input_error.h"
#include "geom/json_reader.h"

namespace thrustspace::alloc::sim {
namespace {

using nlohmann::json;

using geom::require;

void Read(const geom::JsonReader& in, const json& object, const std::string& path, const char* key,
          double& target) {
  if (const auto v = in.OptionalNumber(object, path, key)) target = *v;
}

void Read(const geom::JsonReader& in, const json& object, const std::string& path, const char* key,
          std::optional<double>& target) {
  if (const auto v = in.OptionalNumber(object, path, key)) target = *v;
}

void Read(const geom::JsonReader& in, const json& object, const std::string& path, const char* key,
          Eigen::Vector3d& target) {
  if (object.contains(key)) target = in.Vector3(object.at(key), geom::JsonReader::Join(path, key));
}

}  // namespace

void check_scenario(const Scenario& s, const std::string& source) {
  if (s.duration_s) {
    require(*s.duration_s > 0.0 && *s.duration_s <= 1e6, source, "duration_s",
            "a duration in (0, 1e6] [s]", *s.duration_s);
  }
  require(s.step_s > 0.0 && s.step_s <= 1.0, source, "step_s", "a step in (0, 1] [s]", s.step_s);
  require(s.output_interval_s >= s.step_s, source, "output_interval_s",
          "an interval >= step_s (" + geom::format_number(s.step_s) + ") [s]", s.output_interval_s);
  for (int k = 0; k < 3; ++k) {
    require(s.gains.kp[k] >= 0.0, source, "gains.kp[" + std::to_string(k) + "]",
            "a proportional gain >= 0", s.gains.kp[k]);
    require(s.gains.kd[k] <= 0.0, source, "gains.kd[" + std::to_string(k) + "]",
            "a derivative gain <= 0 (paper 1's sign: negative damps)", s.gains.kd[k]);
  }
  const PwpfParameters& p = s.modulator.pwpf;
  require(p.km > 0.0, source, "modulator.km", "a gain > 0", p.km);
  require(p.tm_s > 0.0, source, "modulator.tm_s", "a time constant > 0 [s]", p.tm_s);
  require(p.u_on > 0.0, source, "modulator.u_on", "a level > 0", p.u_on);
  require(p.u_off >= 0.0 && p.u_off < p.u_on, source, "modulator.u_off",
          "a level in [0, u_on) (u_on = " + geom::format_number(p.u_on) + ")", p.u_off);
  require(s.modulator.pwm.period_s >= s.step_s, source, "modulator.period_s",
          "a PWM period >= step_s [s]", s.modulator.pwm.period_s);
  require(s.modulator.min_on_time_s >= 0.0 && s.modulator.min_on_time_s <= 10.0, source,
          "min_on_time_s", "a time in [0, 10] [s]", s.modulator.min_on_time_s);
  require(s.failure_time_s >= 0.0, source, "failures.at_s", "a time >= 0 [s]", s.failure_time_s);
  require(s.verdict.band_deg > 0.0, source, "verdict.band_deg", "a band > 0 [deg]",
          s.verdict.band_deg);
  require(s.verdict.hold_s >= 0.0, source, "verdict.hold_s", "a time >= 0 [s]", s.verdict.hold_s);
  require(s.verdict.divergence_deg > s.verdict.band_deg && s.verdict.divergence_deg <= 180.0,
          source, "verdict.divergence_deg", "an angle in (band_deg, 180] [deg]",
          s.verdict.divergence_deg);
  require(s.verdict.max_rate_radps > 0.0, source, "verdict.max_rate_radps", "a rate > 0 [rad/s]",
          s.verdict.max_rate_radps);
  for (const auto& [value, field] :
       {std::pair{s.mass.thruster_unit_mass_kg, "mass.thruster_unit_mass_kg"},
        std::pair{s.mass.tank_mass_kg, "mass.tank_mass_kg"},
        std::pair{s.mass.other_mass_kg, "mass.other_mass_kg"}}) {
    if (value) require(*value >= 0.0, source, field, "a mass >= 0 [kg]", *value);
  }
}

Scenario scenario_from_json_text(const std::string& text, const std::string& source) {
  const geom::JsonReader in(source);
  const json root = geom::parse_json(text, source);
  in.Object(root, "",
            {"format", "name", "description", "initial_euler_deg", "target_euler_deg",
             "initial_rate_radps", "duration_s", "step_s", "output_interval_s", "allocator",
             "gains", "modulator", "min_on_time_s", "failures", "verdict", "mass", "control"});
  if (!root.contains("format")) {
    in.Fail("format", std::string("\"") + kScenarioFormat + "\"", "nothing");
  }
  if (in.String(root.at("format"), "format") != kScenarioFormat) {
    in.Fail("format", std::string("\"") + kScenarioFormat + "\"",
            geom::describe_json(root.at("format")));
  }
  Scenario s;
  if (root.contains("name")) s.name = in.String(root.at("name"), "name");
  if (root.contains("description")) in.String(root.at("description"), "description");
  Read(in, root, "", "initial_euler_deg", s.initial_euler_deg);
  Read(in, root, "", "target_euler_deg", s.target_euler_deg);
  Read(in, root, "", "initial_rate_radps", s.initial_rate_radps);
  Read(in, root, "", "duration_s", s.duration_s);
  Read(in, root, "", "step_s", s.step_s);
  Read(in, root, "", "output_interval_s", s.output_interval_s);
  Read(in, root, "", "min_on_time_s", s.modulator.min_on_time_s);
  if (root.contains("allocator")) {
    s.allocator = in.String(root.at("allocator"), "allocator");
    // Checked here, so that a bad name is reported as this file's field (not as a flag).
    const std::vector<std::string> names = allocator_names();
    if (std::find(names.begin(), names.end(), s.allocator) == names.end()) {
      std::string list;
      for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
      in.Fail("allocator", "one of " + list, geom::describe_json(root.at("allocator")));
    }
  }
  if (root.contains("control")) s.control = in.Boolean(root.at("control"), "control");
  if (root.contains("gains")) {
    const json& g = root.at("gains");
    in.Object(g, "gains", {"kp", "kd"});
    Read(in, g, "gains", "kp", s.gains.kp);
    Read(in, g, "gains", "kd", s.gains.kd);
  }
  if (root.contains("modulator")) {
    const json& m = root.at("modulator");
    in.Object(m, "modulator", {"type", "km", "tm_s", "u_on", "u_off", "period_s"});
    if (m.contains("type")) {
      const std::string type = in.String(m.at("type"), "modulator.type");
      if (type == "pwpf") {
        s.modulator.kind = ModulatorKind::kPwpf;
      } else if (type == "pwm") {
        s.modulator.kind = ModulatorKind::kPwm;
      } else {
        in.Fail("modulator.type", "\"pwpf\" or \"pwm\"", "\"" + type + "\"");
      }
    }
    Read(in, m, "modulator", "km", s.modulator.pwpf.km);
    Read(in, m, "modulator", "tm_s", s.modulator.pwpf.tm_s);
    Read(in, m, "modulator", "u_on", s.modulator.pwpf.u_on);
    Read(in, m, "modulator", "u_off", s.modulator.pwpf.u_off);
    Read(in, m, "modulator", "period_s", s.modulator.pwm.period_s);
  }
  if (root.contains("failures")) {
    const json& f = root.at("failures");
    in.Object(f, "failures", {"ids", "at_s"});
    if (f.contains("ids")) s.failed_ids = in.Strings(f.at("ids"), "failures.ids", "thruster ids");
    Read(in, f, "failures", "at_s", s.failure_time_s);
  }
  if (root.contains("verdict")) {
    const json& v = root.at("verdict");
    in.Object(v, "verdict", {"band_deg", "hold_s", "divergence_deg", "max_rate_radps"});
    Read(in, v, "verdict", "band_deg", s.verdict.band_deg);
    Read(in, v, "verdict", "hold_s", s.verdict.hold_s);
    Read(in, v, "verdict", "divergence_deg", s.verdict.divergence_deg);
    Read(in, v, "verdict", "max_rate_radps", s.verdict.max_rate_radps);
  }
  if (root.contains("mass")) {
    const json& m = root.at("mass");
    in.Object(m, "mass", {"thruster_unit_mass_kg", "tank_mass_kg", "other_mass_kg"});
    Read(in, m, "mass", "thruster_unit_mass_kg", s.mass.thruster_unit_mass_kg);
    Read(in, m, "mass", "tank_mass_kg", s.mass.tank_mass_kg);
    Read(in, m, "mass", "other_mass_kg", s.mass.other_mass_kg);
  }
  check_scenario(s, source);
  return s;
}

Scenario scenario_from_json_file(const std::string& path) {
  return scenario_from_json_text(geom::read_text_file(path), path);
}

}  // namespace thrustspace::alloc::sim
