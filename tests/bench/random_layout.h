#pragma once

#include <random>
#include <string>

#include "geom/layout.h"

namespace thrustspace::bench {

// n thrusters with random torque columns (unit directions times a 0.1-0.5 m arm), 0..1 N, and
// a 1e-4 /s failure rate over a 400 s mission: generic position, seeded.
inline geom::Layout RandomLayout(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> arm(0.1, 0.5);
  geom::Layout layout;
  layout.name = "random";
  layout.source = "random";
  layout.mission.duration_s = 400;
  for (int i = 0; i < n; ++i) {
    geom::Thruster t;
    t.id = std::to_string(i + 1);
    const Eigen::Vector3d u(normal(rng), normal(rng), normal(rng));
    t.torque_arm_m = arm(rng) * u.normalized();
    t.max_thrust_N = 1.0;
    t.failure_rate_per_s = 1e-4;
    layout.thrusters.push_back(t);
  }
  return layout;
}

}  // namespace thrustspace::bench
