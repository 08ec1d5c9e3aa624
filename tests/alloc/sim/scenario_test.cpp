#include "alloc/sim/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "geom/input_error.h"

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
    "min_on_time_s": 0.02, "failures": {"ids": ["1", "8"], "at_s": 50},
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

}  // namespace
}  // namespace thrustspace::alloc::sim
