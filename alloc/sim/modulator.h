#pragma once

#include <optional>
#include <vector>

namespace thrustspace::alloc::sim {

// Turns each thruster's continuous thrust command (the allocator's T_i, as a fraction
// r_i = T_i / max_i in [0, 1]) into on/off firing. It sits per thruster, after allocation: every
// thruster of a coupled layout (configurations 2 and 3) serves several axes at once, and only a
// per-thruster modulator keeps each thruster's average thrust, hence the average torque, equal to
// what the allocator chose. A per-axis modulator before allocation would hand the allocator
// pulsed torques and leave it to turn them into thrust levels that an on/off thruster cannot give.

// Paper 1 Table 7 (after Krovel 2005): pre-filter Km / (Tm s + 1) on r - u, Schmitt trigger on at
// u_on, off at u_off.
struct PwpfParameters {
  double km = 4.5;      // [-] pre-filter gain
  double tm_s = 0.15;   // [s] pre-filter time constant
  double u_on = 0.45;   // [-] trigger on level
  double u_off = 0.15;  // [-] trigger off level, < u_on
};

// Plain pulse-width modulation: every period the thruster fires for r x period, rounded to whole
// steps; a pulse shorter than the minimum on-time is dropped.
struct PwmParameters {
  double period_s = 0.1;  // [s]
};

enum class ModulatorKind { kPwpf, kPwm };
const char* modulator_name(ModulatorKind kind);  // "pwpf", "pwm"

struct ModulatorSettings {
  ModulatorKind kind = ModulatorKind::kPwpf;
  PwpfParameters pwpf;
  PwmParameters pwm;
  double min_on_time_s = 0.01;  // [s] a thruster, once on, stays on at least this long
};

// Thruster i's shortest pulse [s]: the larger of the modulator's min_on_time_s and the thruster's
// own (layout `thrusters[].min_on_time_s`, the valve's), so that the pulse obeys both.
std::vector<double> min_on_times_s(const ModulatorSettings& settings,
                                   const std::vector<std::optional<double>>& own);

// One modulator per thruster; advanced once per fixed step. Durations are rounded to whole steps.
class Modulator {
 public:
  // `min_on_time_s`: per thruster (min_on_times_s); empty: settings.min_on_time_s for all.
  Modulator(const ModulatorSettings& settings, int thrusters, double step_s,
            const std::vector<double>& min_on_time_s = {});

  // Commands r_i in [0, 1] (clamped) for the coming step; returns which thrusters fire during it.
  const std::vector<bool>& Step(const std::vector<double>& fraction);

  // Pulses started so far, per thruster.
  const std::vector<int>& pulses() const { return pulses_; }

 private:
  ModulatorSettings settings_;
  double decay_;                   // exp(-step / Tm)
  std::vector<int> min_on_steps_;  // per thruster
  int period_steps_;
  long long step_count_ = 0;
  std::vector<double> filter_;      // PWPF pre-filter state
  std::vector<int> on_steps_left_;  // steps this pulse must still last (min on-time, PWM width)
  std::vector<bool> on_;
  std::vector<int> pulses_;
};

}  // namespace thrustspace::alloc::sim
