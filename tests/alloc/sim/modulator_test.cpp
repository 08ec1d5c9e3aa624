#include "alloc/sim/modulator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace thrustspace::alloc::sim {
namespace {

constexpr double kStep_s = 1e-3;

// Fraction of steps on over `seconds` after a settling second, for a constant command.
double DutyCycle(const ModulatorSettings& settings, double r, double seconds = 60.0) {
  Modulator m(settings, 1, kStep_s);
  const std::vector<double> command{r};
  for (int k = 0; k < 1000; ++k) m.Step(command);
  long on = 0, total = std::lround(seconds / kStep_s);
  for (long k = 0; k < total; ++k) on += m.Step(command)[0];
  return static_cast<double>(on) / total;
}

// The PWPF static characteristic: off from u_off up to u_on towards Km r, on from u_on down to
// u_off towards Km (r - 1).
double ClosedFormDuty(const PwpfParameters& p, double r) {
  const double off = p.tm_s * std::log((p.km * r - p.u_off) / (p.km * r - p.u_on));
  const double on = p.tm_s * std::log((p.u_on - p.km * (r - 1)) / (p.u_off - p.km * (r - 1)));
  return on / (on + off);
}

TEST(Modulator, PwpfDutyCycleMatchesClosedForm) {
  ModulatorSettings settings;  // Table 7
  settings.min_on_time_s = 0.0;
  EXPECT_EQ(settings.pwpf.km, 4.5);
  EXPECT_EQ(settings.pwpf.tm_s, 0.15);
  EXPECT_EQ(settings.pwpf.u_on, 0.45);
  EXPECT_EQ(settings.pwpf.u_off, 0.15);
  for (double r : {0.15, 0.3, 0.5, 0.8, 0.95}) {
    SCOPED_TRACE(r);
    EXPECT_NEAR(DutyCycle(settings, r), ClosedFormDuty(settings.pwpf, r), 0.01);
  }
}

TEST(Modulator, PwpfDeadZoneAndSaturation) {
  ModulatorSettings settings;
  settings.min_on_time_s = 0.0;
  // Km r must exceed u_on: below r = 0.1 the thruster never fires.
  EXPECT_EQ(DutyCycle(settings, 0.099), 0.0);
  EXPECT_EQ(DutyCycle(settings, 0.0), 0.0);
  // A full command still pulses: on, the filter decays from u_on to u_off (Tm ln 3 = 0.165 s),
  // off, it climbs back within about 11 ms, so the largest duty cycle is about 0.94.
  EXPECT_NEAR(DutyCycle(settings, 1.0), ClosedFormDuty(settings.pwpf, 1.0), 0.01);
  EXPECT_NEAR(DutyCycle(settings, 1.0), 0.939, 0.005);
  EXPECT_EQ(DutyCycle(settings, 1.7), DutyCycle(settings, 1.0));  // clamped
}

TEST(Modulator, MinimumOnTimeHoldsPulses) {
  ModulatorSettings settings;
  settings.min_on_time_s = 0.05;
  Modulator m(settings, 1, 0.01);
  const std::vector<double> r{0.12};
  int run = 0, shortest = 1 << 30;
  for (int k = 0; k < 20000; ++k) {
    if (m.Step(r)[0]) {
      ++run;
    } else if (run > 0) {
      shortest = std::min(shortest, run);
      run = 0;
    }
  }
  EXPECT_GT(m.pulses()[0], 10);
  EXPECT_GE(shortest, 5);  // 50 ms at 10 ms steps
}

// A thruster's own minimum on-time (layout min_on_time_s) and the modulator's: each pulse obeys
// the larger, per thruster.
TEST(Modulator, PerThrusterMinimumOnTimeIsTheLargerOfTheTwo) {
  ModulatorSettings settings;
  settings.min_on_time_s = 0.02;
  const std::vector<double> own = min_on_times_s(settings, {std::nullopt, 0.01, 0.08});
  EXPECT_EQ(own, (std::vector<double>{0.02, 0.02, 0.08}));
  Modulator m(settings, 3, 0.01, own);
  const std::vector<double> r{0.12, 0.12, 0.12};
  std::vector<int> run(3, 0), shortest(3, 1 << 30);
  for (int k = 0; k < 20000; ++k) {
    const std::vector<bool>& on = m.Step(r);
    for (int i = 0; i < 3; ++i) {
      if (on[i]) {
        ++run[i];
      } else if (run[i] > 0) {
        shortest[i] = std::min(shortest[i], run[i]);
        run[i] = 0;
      }
    }
  }
  EXPECT_EQ(shortest[0], shortest[1]);  // both 20 ms: the thruster's 10 ms is below it
  EXPECT_GE(shortest[0], 2);
  EXPECT_GE(shortest[2], 8);                // 80 ms
  EXPECT_LT(m.pulses()[2], m.pulses()[0]);  // longer pulses, fewer of them
}

TEST(Modulator, PwmWidthAndMinimumImpulseBit) {
  ModulatorSettings settings;
  settings.kind = ModulatorKind::kPwm;
  settings.pwm.period_s = 0.1;
  settings.min_on_time_s = 0.02;
  EXPECT_NEAR(DutyCycle(settings, 0.3, 10.0), 0.3, 1e-9);
  EXPECT_NEAR(DutyCycle(settings, 0.7, 10.0), 0.7, 1e-9);
  EXPECT_EQ(DutyCycle(settings, 0.015, 10.0), 0.0);  // 1.5 ms < 20 ms minimum on-time
  Modulator m(settings, 2, 0.01);
  for (int k = 0; k < 100; ++k) m.Step({0.5, 1.0});
  EXPECT_EQ(m.pulses()[0], 10);  // one pulse per period
  EXPECT_EQ(m.pulses()[1], 1);   // always on: one long pulse
  EXPECT_STREQ(modulator_name(ModulatorKind::kPwm), "pwm");
}

}  // namespace
}  // namespace thrustspace::alloc::sim
