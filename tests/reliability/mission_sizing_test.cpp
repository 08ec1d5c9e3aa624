#include "reliability/mission_sizing.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "geom/input_error.h"

namespace thrustspace::reliability {
namespace {

TEST(MissionSizing, Paper1Table1Mission) {
  // Paper 1, "Allocation of reliability": 3 axes, 400 s, 1e-4 /s, target 0.995.
  const MissionSizing s = mission_sizing(3, 400, 1e-4, 0.995);
  EXPECT_DOUBLE_EQ(s.thruster_reliability, std::exp(-0.04));
  EXPECT_NEAR(s.thruster_reliability, 0.9608, 5e-5);
  EXPECT_NEAR(s.series_reliability, 0.7866, 5e-5);
  EXPECT_DOUBLE_EQ(s.series_reliability, std::exp(-0.24));
  EXPECT_NEAR(s.required_thruster_reliability, 0.9991, 1e-4);
  EXPECT_DOUBLE_EQ(s.required_thruster_reliability, std::pow(0.995, 1.0 / 6));
  EXPECT_EQ(s.thrusters_per_channel, 3);
  EXPECT_EQ(s.redundancy_level, 2);
  EXPECT_EQ(s.n_max, 18);
  EXPECT_EQ(s.n_min, 8);
}

TEST(MissionSizing, ChannelCountSatisfiesEq4AndIsTheSmallest) {
  for (double target : {0.9, 0.99, 0.995, 0.9999, 0.999999}) {
    for (double rate : {1e-6, 1e-5, 1e-4, 1e-3}) {
      const MissionSizing s = mission_sizing(3, 400, rate, target);
      const double f = 1 - std::exp(-rate * 400);
      const int m = s.thrusters_per_channel;
      EXPECT_GE(1 - std::pow(f, m), s.required_thruster_reliability * (1 - 1e-15));
      if (m > 1) {
        EXPECT_LT(1 - std::pow(f, m - 1), s.required_thruster_reliability);
      }
    }
  }
  EXPECT_EQ(mission_sizing(3, 400, 0.0, 0.995).thrusters_per_channel, 1);
}

TEST(MissionSizing, BadFlagsNameTheFlag) {
  EXPECT_THAT([] { mission_sizing(0, 400, 1e-4, 0.995); },
              ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("--dimensions")));
  EXPECT_THAT([] { mission_sizing(3, -1, 1e-4, 0.995); },
              ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("--duration")));
  EXPECT_THAT([] { mission_sizing(3, 400, -1e-4, 0.995); },
              ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("--failure-rate")));
  EXPECT_THAT([] { mission_sizing(3, 400, 1e-4, 1.0); },
              ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("--target")));
}

}  // namespace
}  // namespace thrustspace::reliability
