#include "alloc/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "alloc/allocator.h"
#include "geom/input_error.h"
#include "geom/json_fields.h"
#include "geom/json_reader.h"

namespace thrustspace::alloc::sim {
namespace {

using geom::Range;
using geom::require;

// The one field list of a scenario file (alloc/sim/README.md): read, written and range-checked
// from here. Checks relating two fields are in check_scenario.
template <class Archive>
void Fields(Archive& a, Scenario& s) {
  a("name", s.name);
  a("description", s.description);
  a("initial_euler_deg", s.initial_euler_deg);
  a("target_euler_deg", s.target_euler_deg);
  a("initial_rate_radps", s.initial_rate_radps);
  a("duration_s", s.duration_s, Range::AboveUpTo(0.0, 1e6, "a duration in (0, 1e6] [s]"));
  a("step_s", s.step_s, Range::AboveUpTo(0.0, 1.0, "a step in (0, 1] [s]"));
  a("output_interval_s", s.output_interval_s);
  a("allocator", s.allocator, allocator_names());
  a.Group("gains", [&](auto& g) {
    g("kp", s.gains.kp, Range::AtLeast(0.0, "a proportional gain >= 0"));
    g("kd", s.gains.kd,
      Range::AtMost(0.0, "a derivative gain <= 0 (paper 1's sign: negative damps)"));
    g("max_rate_radps", s.gains.max_rate_radps,
      Range::AboveUpTo(0.0, 10.0, "a rate limit in (0, 10] [rad/s]"));
  });
  a.Group("modulator", [&](auto& m) {
    m.Choice("type", s.modulator.kind,
             geom::ChoiceNames<ModulatorKind>{{"pwpf", ModulatorKind::kPwpf},
                                              {"pwm", ModulatorKind::kPwm}});
    m("km", s.modulator.pwpf.km, Range::Above(0.0, "a gain > 0"));
    m("tm_s", s.modulator.pwpf.tm_s, Range::Above(0.0, "a time constant > 0 [s]"));
    m("u_on", s.modulator.pwpf.u_on, Range::Above(0.0, "a level > 0"));
    m("u_off", s.modulator.pwpf.u_off);
    m("period_s", s.modulator.pwm.period_s);
  });
  a("min_on_time_s", s.modulator.min_on_time_s, Range::Closed(0.0, 10.0, "a time in [0, 10] [s]"));
  a.Group("failures", [&](auto& f) {
    f("ids", s.failed_ids, "thruster ids");
    f("stuck_on_ids", s.stuck_on_ids, "thruster ids");
    f("degraded_ids", s.degraded_ids, "thruster ids");
    f("at_s", s.failure_time_s, Range::AtLeast(0.0, "a time >= 0 [s]"));
  });
  a.Group("verdict", [&](auto& v) {
    v("band_deg", s.verdict.band_deg, Range::Above(0.0, "a band > 0 [deg]"));
    v("hold_s", s.verdict.hold_s, Range::AtLeast(0.0, "a time >= 0 [s]"));
    v("divergence_deg", s.verdict.divergence_deg);
    v("max_rate_radps", s.verdict.max_rate_radps, Range::Above(0.0, "a rate > 0 [rad/s]"));
  });
  a.Group("mass", [&](auto& m) {
    const Range mass = Range::AtLeast(0.0, "a mass >= 0 [kg]");
    m("thruster_unit_mass_kg", s.mass.thruster_unit_mass_kg, mass);
    m("tank_mass_kg", s.mass.tank_mass_kg, mass);
    m("other_mass_kg", s.mass.other_mass_kg, mass);
  });
  a("control", s.control);
}

}  // namespace

void check_scenario(const Scenario& scenario, const std::string& source) {
  Scenario s = scenario;  // the field list takes a mutable struct; the checker only reads
  geom::JsonFieldChecker checker(source);
  Fields(checker, s);
  require(s.output_interval_s >= s.step_s, source, "output_interval_s",
          "an interval >= step_s (" + geom::format_number(s.step_s) + ") [s]", s.output_interval_s);
  const PwpfParameters& p = s.modulator.pwpf;
  require(p.u_off >= 0.0 && p.u_off < p.u_on, source, "modulator.u_off",
          "a level in [0, u_on) (u_on = " + geom::format_number(p.u_on) + ")", p.u_off);
  require(s.modulator.pwm.period_s >= s.step_s, source, "modulator.period_s",
          "a PWM period >= step_s [s]", s.modulator.pwm.period_s);
  require(s.verdict.divergence_deg > s.verdict.band_deg && s.verdict.divergence_deg <= 180.0,
          source, "verdict.divergence_deg", "an angle in (band_deg, 180] [deg]",
          s.verdict.divergence_deg);
}

Scenario scenario_from_json_text(const std::string& text, const std::string& source) {
  const geom::JsonReader in(source);
  const nlohmann::json root = geom::parse_json(text, source);
  in.Format(root, kScenarioFormat);
  Scenario s;
  geom::JsonFieldReader reader(in, root, "");
  reader.Read([&](auto& a) { Fields(a, s); }, {"format"});
  check_scenario(s, source);
  return s;
}

Scenario scenario_from_json_file(const std::string& path) {
  return scenario_from_json_text(geom::read_text_file(path), path);
}

nlohmann::json scenario_to_json(const Scenario& scenario) {
  Scenario s = scenario;
  geom::JsonFieldWriter writer;
  writer.out["format"] = kScenarioFormat;
  Fields(writer, s);
  return writer.out;
}

}  // namespace thrustspace::alloc::sim
