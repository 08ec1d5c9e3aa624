#include "alloc/sim/modulator.h"

#include <algorithm>
#include <cmath>

namespace thrustspace::alloc::sim {

const char* modulator_name(ModulatorKind kind) {
  return kind == ModulatorKind::kPwpf ? "pwpf" : "pwm";
}

Modulator::Modulator(const ModulatorSettings& settings, int thrusters, double step_s)
    : settings_(settings),
      decay_(std::exp(-step_s / settings.pwpf.tm_s)),
      min_on_steps_(
          std::max(1, static_cast<int>(std::ceil(settings.min_on_time_s / step_s - 1e-9)))),
      period_steps_(std::max(1, static_cast<int>(std::lround(settings.pwm.period_s / step_s)))),
      filter_(thrusters, 0.0),
      on_steps_left_(thrusters, 0),
      on_(thrusters, false),
      pulses_(thrusters, 0) {}

const std::vector<bool>& Modulator::Step(const std::vector<double>& fraction) {
  const int n = static_cast<int>(on_.size());
  const bool period_start = step_count_ % period_steps_ == 0;
  for (int i = 0; i < n; ++i) {
    const double r = std::clamp(fraction[i], 0.0, 1.0);
    const bool was_on = on_[i];
    bool on = was_on;
    if (settings_.kind == ModulatorKind::kPwpf) {
      // Pre-filter on the error r - u, integrated exactly over the step with u held.
      const double drive = settings_.pwpf.km * (r - (was_on ? 1.0 : 0.0));
      filter_[i] = drive + (filter_[i] - drive) * decay_;
      if (!was_on && filter_[i] >= settings_.pwpf.u_on) on = true;
      if (was_on && filter_[i] <= settings_.pwpf.u_off && on_steps_left_[i] <= 0) on = false;
    } else {
      if (period_start) {
        int width = static_cast<int>(std::lround(r * period_steps_));
        if (width > 0 && width < min_on_steps_) width = 0;  // below the minimum impulse bit
        on_steps_left_[i] = width;
        on = width > 0;
      } else {
        on = on_steps_left_[i] > 0;
      }
    }
    if (on && !was_on) {
      ++pulses_[i];
      if (settings_.kind == ModulatorKind::kPwpf) on_steps_left_[i] = min_on_steps_;
    }
    if (on) {
      --on_steps_left_[i];
    }
    on_[i] = on;
  }
  ++step_count_;
  return on_;
}

}  // namespace thrustspace::alloc::sim
