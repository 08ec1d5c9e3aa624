#include "alloc/sim/modulator.h"

#include <algorithm>
#include <cmath>

namespace thrustspace::alloc::sim {

const char* modulator_name(ModulatorKind kind) {
  return kind == ModulatorKind::kPwpf ? "pwpf" : "pwm";
}

std::vector<double> min_on_times_s(const ModulatorSettings& settings,
                                   const std::vector<std::optional<double>>& own) {
  std::vector<double> out;
  for (const std::optional<double>& t : own)
    out.push_back(std::max(settings.min_on_time_s, t.value_or(0.0)));
  return out;
}

Modulator::Modulator(const ModulatorSettings& settings, int thrusters, double step_s,
                     const std::vector<double>& min_on_time_s)
    : settings_(settings),
      decay_(std::exp(-step_s / settings.pwpf.tm_s)),
      min_on_steps_(thrusters),
      period_steps_(std::max(1, static_cast<int>(std::lround(settings.pwm.period_s / step_s)))),
      filter_(thrusters, 0.0),
      on_steps_left_(thrusters, 0),
      on_(thrusters, false),
      pulses_(thrusters, 0) {
  for (int i = 0; i < thrusters; ++i) {
    const double t =
        min_on_time_s.empty() ? settings.min_on_time_s : min_on_time_s[static_cast<std::size_t>(i)];
    min_on_steps_[static_cast<std::size_t>(i)] =
        std::max(1, static_cast<int>(std::ceil(t / step_s - 1e-9)));
  }
}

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
        if (width > 0 && width < min_on_steps_[i]) width = 0;  // below the minimum impulse bit
        on_steps_left_[i] = width;
        on = width > 0;
      } else {
        on = on_steps_left_[i] > 0;
      }
    }
    if (on && !was_on) {
      ++pulses_[i];
      if (settings_.kind == ModulatorKind::kPwpf) on_steps_left_[i] = min_on_steps_[i];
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
