#pragma once

#include <string>

namespace thrustspace::reliability {

// Paper 1 (Ghobadi et al. 2020), "Allocation of reliability", Eqs. 1-7: how many thrusters a
// mission of D controlled dimensions needs when each thruster fails at a constant rate.
struct MissionSizing {
  double thruster_reliability = 0.0;           // Eq. 2: e^(-lambda t)
  double series_reliability = 0.0;             // Eq. 1: 2D thrusters in series
  double required_thruster_reliability = 0.0;  // Eq. 3: R_TD^(1/2D), per channel
  int thrusters_per_channel = 0;               // Eq. 4: the smallest m
  int redundancy_level = 0;                    // Eq. 5: m - 1
  int n_max = 0;                               // Eq. 6: 2 D (n_r + 1), one channel per thruster
  int n_min = 0;                               // Eq. 7: D - 1 + 2 (n_r + 1), Crawford's minimum
  // Eq. 4 has no answer when a thruster is certain to fail within the duration (reliability 0),
  // and none worth the name beyond kMaxThrustersPerChannel: then `sized` is false, `why` says
  // which, and the counts above are 0.
  bool sized = true;
  std::string why;
  double required_thruster_unreliability = 0.0;  // 1 - Eq. 3, computed without cancellation
};

inline constexpr int kMaxThrustersPerChannel = 1000000;

// dimensions >= 1; duration_s > 0; failure_rate_per_s >= 0; 0 < target_reliability < 1. Throws
// geom::InputError naming the flag (--dimensions, --duration, --failure-rate, --target).
MissionSizing mission_sizing(int dimensions, double duration_s, double failure_rate_per_s,
                             double target_reliability);

}  // namespace thrustspace::reliability
