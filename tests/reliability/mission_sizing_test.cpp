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

// Issue 25 item 10: both used to answer "1 thruster per channel".
TEST(MissionSizing, CertainFailureHasNoCountAndTargetsNearOneKeepTheirDigits) {
  const MissionSizing certain = mission_sizing(3, 1e6, 1e-2, 0.995);  // lambda t = 1e4
  EXPECT_FALSE(certain.sized);
  EXPECT_EQ(certain.thruster_reliability, 0.0);
  EXPECT_THAT(certain.why, ::testing::HasSubstr("no number of thrusters per channel"));
  EXPECT_EQ(certain.thrusters_per_channel, 0);

  // 1 - 2^-53 rounds R_TDi = target^(1/6) to 1.0 in double; the count comes from the logarithms:
  // 1 - R_TDi = 2^-53 / 6 (to first order), F = 1 - e^-0.04, m = ceil(ln(1 - R_TDi) / ln F) = 12.
  const double target = 1.0 - 0x1p-53;
  const MissionSizing near_one = mission_sizing(3, 400, 1e-4, target);
  ASSERT_TRUE(near_one.sized);
  EXPECT_NEAR(near_one.required_thruster_unreliability, 0x1p-53 / 6, 1e-25);
  const double f = -std::expm1(-0.04);
  const int m = near_one.thrusters_per_channel;
  EXPECT_EQ(m, static_cast<int>(std::ceil(std::log(0x1p-53 / 6) / std::log(f))));
  EXPECT_EQ(m, 12);
  EXPECT_LE(std::pow(f, m), near_one.required_thruster_unreliability);
  EXPECT_GT(std::pow(f, m - 1), near_one.required_thruster_unreliability);

  const MissionSizing huge = mission_sizing(3, 400, 1e-2, 0.999);  // F = 1 - e^-4 = 0.98
  ASSERT_TRUE(huge.sized);
  EXPECT_GT(huge.thrusters_per_channel, 300);
  EXPECT_FALSE(mission_sizing(3, 4000, 1e-2, 0.999).sized);  // F = 1 - e^-40 ~ 1 - 4e-18 -> 1
}

TEST(MissionSizing, BadFlagsNameTheFlag) {
  EXPECT_THAT([] { mission_sizing(0, 400, 1e-4, 0.995); },
              ::testing::ThrowsMessage<geom::InputError>(
                  ::testing::HasSubstr("mission_sizing(dimensions)")));
  EXPECT_THAT([] { mission_sizing(3, -1, 1e-4, 0.995); },
              ::testing::ThrowsMessage<geom::InputError>(
                  ::testing::HasSubstr("mission_sizing(duration_s)")));
  EXPECT_THAT([] { mission_sizing(3, 400, -1e-4, 0.995); },
              ::testing::ThrowsMessage<geom::InputError>(
                  ::testing::HasSubstr("mission_sizing(failure_rate_per_s)")));
  EXPECT_THAT([] { mission_sizing(3, 400, 1e-4, 1.0); },
              ::testing::ThrowsMessage<geom::InputError>(
                  ::testing::HasSubstr("mission_sizing(target_reliability)")));
}

}  // namespace
}  // namespace thrustspace::reliability
