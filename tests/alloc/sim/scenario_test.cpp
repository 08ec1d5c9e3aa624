#include "alloc/sim/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "alloc/sim/six_dof_scenario.h"
#include "geom/input_error.h"
#include "geom/json_reader.h"

namespace thrustspace::alloc::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(Scenario, DefaultsArePaperOnesManoeuvre) {
  const Scenario s;
  EXPECT_EQ(s.initial_euler_deg, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(s.target_euler_deg, Eigen::Vector3d(10, 20, -15));  // yaw, pitch, roll
  EXPECT_EQ(s.step_s, 0.01);
  EXPECT_EQ(s.allocator, "lp");
  EXPECT_FALSE(s.duration_s.has_value());  // the layout's mission duration (400 s in paper 1)
  EXPECT_EQ(s.modulator.kind, ModulatorKind::kPwpf);
  EXPECT_NO_THROW(check_scenario(s, "defaults"));
}

TEST(Scenario, ReadsEveryKey) {
  const Scenario s = scenario_from_json_text(R"({
    "format": "thrustspace-scenario/1", "name": "slew", "description": "test",
    "initial_euler_deg": [1, 2, 3], "target_euler_deg": [4, 5, 6], "initial_rate_radps": [0.01, 0, 0],
    "duration_s": 100, "step_s": 0.005, "output_interval_s": 0.05, "allocator": "qp",
    "gains": {"kp": [1, 2, 3], "kd": [-1, -2, -3]},
    "modulator": {"type": "pwm", "km": 4, "tm_s": 0.2, "u_on": 0.5, "u_off": 0.1, "period_s": 0.2},
    "min_on_time_s": 0.02, "failures": {"ids": ["1", "8"], "stuck_on_ids": ["3"], "degraded_ids": ["4"], "at_s": 50},
    "verdict": {"band_deg": 1, "hold_s": 10, "divergence_deg": 60, "max_rate_radps": 0.5},
    "mass": {"thruster_unit_mass_kg": 0.1, "tank_mass_kg": 1, "other_mass_kg": 3},
    "control": true})",
                                             "s.json");
  EXPECT_EQ(s.name, "slew");
  EXPECT_EQ(s.target_euler_deg, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(*s.duration_s, 100.0);
  EXPECT_EQ(s.allocator, "qp");
  EXPECT_EQ(s.gains.kd, Eigen::Vector3d(-1, -2, -3));
  EXPECT_EQ(s.modulator.kind, ModulatorKind::kPwm);
  EXPECT_EQ(s.modulator.pwm.period_s, 0.2);
  EXPECT_EQ(s.modulator.min_on_time_s, 0.02);
  EXPECT_EQ(s.failed_ids, (std::vector<std::string>{"1", "8"}));
  EXPECT_EQ(s.stuck_on_ids, (std::vector<std::string>{"3"}));
  EXPECT_EQ(s.degraded_ids, (std::vector<std::string>{"4"}));
  EXPECT_EQ(s.failure_time_s, 50.0);
  EXPECT_EQ(s.verdict.band_deg, 1.0);
  EXPECT_EQ(*s.mass.other_mass_kg, 3.0);
}

TEST(Scenario, BadInputNamesFileAndField) {
  const auto bad = [](const std::string& body) {
    return [body] {
      scenario_from_json_text(std::string(R"({"format": "thrustspace-scenario/1")") + body + "}",
                              "bad.json");
    };
  };
  using E = geom::InputError;
  EXPECT_THAT(bad(R"(, "stepp_s": 1)"),
              ThrowsMessage<E>(HasSubstr("bad.json: stepp_s: expected one of the keys")));
  EXPECT_THAT(bad(R"(, "step_s": 0)"),
              ThrowsMessage<E>(HasSubstr("step_s: expected a step in (0, 1]")));
  EXPECT_THAT(bad(R"(, "step_s": "fast")"),
              ThrowsMessage<E>(HasSubstr("step_s: expected a number")));
  EXPECT_THAT(bad(R"(, "target_euler_deg": [1, 2])"),
              ThrowsMessage<E>(HasSubstr("target_euler_deg: expected an array of 3 numbers")));
  EXPECT_THAT(bad(R"(, "modulator": {"u_on": 0.1, "u_off": 0.2})"),
              ThrowsMessage<E>(HasSubstr("modulator.u_off: expected a level in [0, u_on)")));
  EXPECT_THAT(bad(R"(, "modulator": {"type": "bang"})"),
              ThrowsMessage<E>(HasSubstr("modulator.type: expected \"pwpf\" or \"pwm\"")));
  EXPECT_THAT(bad(R"(, "gains": {"kd": [1, -1, -1]})"),
              ThrowsMessage<E>(HasSubstr("gains.kd[0]: expected a derivative gain <= 0")));
  EXPECT_THAT(bad(R"(, "failures": {"ids": [1]})"),
              ThrowsMessage<E>(HasSubstr("failures.ids[0]: expected a string")));
  EXPECT_THAT(bad(R"(, "output_interval_s": 0.001)"),
              ThrowsMessage<E>(HasSubstr("output_interval_s: expected an interval >= step_s")));
  EXPECT_THAT(bad(R"(, "control": 1)"),
              ThrowsMessage<E>(HasSubstr("control: expected true or false")));
  EXPECT_THAT(bad(R"(, "step_s": 0.01, "step_s": 0.02)"),
              ThrowsMessage<E>(HasSubstr("each key once")));
  EXPECT_THAT([] { scenario_from_json_text(R"({"format": "thrustspace-layout/1"})", "x.json"); },
              ThrowsMessage<E>(HasSubstr("x.json: format: expected \"thrustspace-scenario/1\"")));
  EXPECT_THAT([] { scenario_from_json_text(R"({"format": )", "x.json"); },
              ThrowsMessage<E>(HasSubstr("x.json: expected well-formed JSON")));
  EXPECT_THAT([] { scenario_from_json_file("/nonexistent/s.json"); },
              ThrowsMessage<E>(HasSubstr("/nonexistent/s.json: expected a readable file")));
}

// One field list per struct reads and writes: a written scenario reads back to itself, every key
// of the format is written (the every-key fuzz seed sets each one to a non-default value), and
// each written value is the one read.
TEST(Scenario, WritesWhatItReads) {
  const std::string every_key =
      geom::read_text_file(std::string(THRUSTSPACE_SCENARIO_SEEDS_DIR) + "/every-key.json");
  const Scenario s = scenario_from_json_text(every_key, "every-key.json");
  const nlohmann::json written = scenario_to_json(s);
  EXPECT_EQ(written, nlohmann::json::parse(every_key));
  const Scenario back = scenario_from_json_text(written.dump(), "written.json");
  EXPECT_EQ(scenario_to_json(back), written);
  EXPECT_EQ(back.gains.kd, s.gains.kd);
  EXPECT_EQ(back.modulator.kind, ModulatorKind::kPwm);
  // Defaults: an unset duration stays unset (the layout's mission duration decides).
  const nlohmann::json defaults = scenario_to_json(Scenario{});
  EXPECT_FALSE(defaults.contains("duration_s"));
  EXPECT_EQ(defaults.at("modulator").at("type"), "pwpf");
  EXPECT_EQ(scenario_to_json(scenario_from_json_text(defaults.dump(), "d.json")), defaults);
}

TEST(SixDofScenario, WritesWhatItReads) {
  for (const char* name :
       {"taheri2020-nominal.json", "taheri2020-failure-u10.json", "taheri2020-failure-u5.json"}) {
    SCOPED_TRACE(name);
    const SixDofScenario s =
        six_dof_scenario_from_json_file(std::string(THRUSTSPACE_SCENARIOS_DIR) + "/" + name);
    const nlohmann::json written = six_dof_scenario_to_json(s);
    const SixDofScenario back = six_dof_scenario_from_json_text(written.dump(), "written.json");
    EXPECT_EQ(six_dof_scenario_to_json(back), written);
    EXPECT_EQ(back.failed_ids, s.failed_ids);
    EXPECT_EQ(back.w_mf_failure, s.w_mf_failure);
    EXPECT_EQ(back.attitude.q1, s.attitude.q1);
    // Every value the file gives is written as given.
    const nlohmann::json file = nlohmann::json::parse(
        geom::read_text_file(std::string(THRUSTSPACE_SCENARIOS_DIR) + "/" + name));
    for (const auto& [key, value] : file.items()) {
      if (value.is_object()) {
        for (const auto& [inner, v] : value.items()) EXPECT_EQ(written.at(key).at(inner), v) << key;
      } else {
        EXPECT_EQ(written.at(key), value) << key;
      }
    }
  }
  SixDofScenario changed;
  changed.attitude_error = AngleError::kSine;
  changed.settling.hold_s = 12.5;
  changed.orbit.raan_deg = 33.0;
  changed.controller = SixDofController::kLyapunov;
  changed.w_mf_failure_tries = {0.93, 0.7};
  changed.lyapunov.k3 = Eigen::Vector3d(1.0, 2.0, 3.0);
  const nlohmann::json written = six_dof_scenario_to_json(changed);
  EXPECT_EQ(written.at("attitude_error"), "sin(theta)");
  EXPECT_EQ(written.at("controller"), "lyapunov");
  EXPECT_EQ(written.at("lyapunov").at("k3"), nlohmann::json({1.0, 2.0, 3.0}));
  // Table 3's gains are the defaults.
  EXPECT_EQ(six_dof_scenario_to_json(SixDofScenario{}).at("lyapunov").at("k1"),
            nlohmann::json({3.44e-2, 3.20e-2, 3.39e-2}));
  EXPECT_EQ(six_dof_scenario_to_json(SixDofScenario{}).at("controller"), "dp");
  const SixDofScenario back = six_dof_scenario_from_json_text(written.dump(), "w.json");
  EXPECT_EQ(back.controller, SixDofController::kLyapunov);
  EXPECT_EQ(back.w_mf_failure_tries, changed.w_mf_failure_tries);
  EXPECT_EQ(back.lyapunov.k3, changed.lyapunov.k3);
  EXPECT_EQ(back.attitude_error, AngleError::kSine);
  EXPECT_EQ(back.settling.hold_s, 12.5);
  EXPECT_EQ(back.orbit.raan_deg, 33.0);
}

TEST(SixDofScenario, RangesComeFromTheFieldList) {
  using E = geom::InputError;
  const auto bad = [](const std::string& body) {
    return [body] {
      six_dof_scenario_from_json_text(
          std::string(R"({"format": "thrustspace-scenario-6dof/1", )") + body + "}", "bad.json");
    };
  };
  EXPECT_THAT(bad(R"("attitude": {"r": 0})"),
              ThrowsMessage<E>(HasSubstr("bad.json: attitude.r: expected a weight in (0, 1e12]")));
  EXPECT_THAT(bad(R"("initial_velocity_mps": [0, 200, 0])"),
              ThrowsMessage<E>(HasSubstr("initial_velocity_mps[1]: expected a velocity within")));
  EXPECT_THAT(
      bad(R"("orbit": {"eccentricity": 0.95})"),
      ThrowsMessage<E>(HasSubstr("orbit.eccentricity: expected an eccentricity in [0, 0.9)")));
  EXPECT_THAT(bad(R"("actions": 2)"), ThrowsMessage<E>(HasSubstr("actions: expected 3 to 255")));
  EXPECT_THAT(bad(R"("settling": {"bogus": 1})"),
              ThrowsMessage<E>(HasSubstr("settling.bogus: expected one of the keys fraction,")));
  EXPECT_THAT(bad(R"("attitude_error": "cos")"),
              ThrowsMessage<E>(
                  HasSubstr("expected \"2sin(theta/2)\" or \"sin(theta)\" (Eq. 18 as printed)")));
  EXPECT_THAT(bad(R"("w_mf_failure_tries": [0.9, -1])"),
              ThrowsMessage<E>(HasSubstr("bad.json: w_mf_failure_tries[1]: expected a weight")));
  EXPECT_THAT(bad(R"("w_mf_failure_tries": 0.9)"),
              ThrowsMessage<E>(HasSubstr("w_mf_failure_tries: expected an array of numbers")));
  EXPECT_THAT(bad(R"("controller": "pid")"),
              ThrowsMessage<E>(HasSubstr("bad.json: controller: expected \"dp\" or \"lyapunov\"")));
  EXPECT_THAT(bad(R"("lyapunov": {"k2": [1, 0, 1]})"),
              ThrowsMessage<E>(HasSubstr("bad.json: lyapunov.k2[1]: expected a gain in (0, 1e4]")));
  // A value set in code is checked by the same list.
  SixDofScenario s;
  s.failed_attitude.horizon_s = -1.0;
  EXPECT_THAT([&] { check_six_dof_scenario(s, "code"); },
              ThrowsMessage<E>(HasSubstr("code: failed_attitude.horizon_s: expected a horizon")));
  Scenario a;
  a.allocator = "bogus";
  EXPECT_THAT([&] { check_scenario(a, "code"); },
              ThrowsMessage<E>(HasSubstr("code: allocator: expected one of pinv, rpi")));
}

}  // namespace
}  // namespace thrustspace::alloc::sim
