#include "alloc/sim/dp_policy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>
#include <tuple>

#include "geom/input_error.h"
#include "tests/test_support.h"

namespace thrustspace::alloc::sim {
namespace {

DpProblem Small() {
  DpProblem p;
  p.name = "small";
  p.state1_max = 2.0;
  p.state2_max = 1.0;
  p.points = 10;
  p.smallest_fraction = 0.05;
  p.actions = 5;
  p.action_min = -0.5;
  p.action_max = 0.5;
  p.gain = 1.0;
  p.q1 = 1.0;
  p.q2 = 0.5;
  p.r = 0.2;
  p.horizon_s = 4.0;
  p.step_s = 1.0;
  return p;
}

// Bilinear interpolation of a row-major (i * n2 + j) table, states clamped: the paper's J*(S1',
// S2').
double Interpolate(const std::vector<double>& g1, const std::vector<double>& g2,
                   const std::vector<double>& table, double x, double v) {
  auto bracket = [](const std::vector<double>& g, double s, int& a, double& w) {
    s = std::clamp(s, g.front(), g.back());
    a = 0;
    while (a + 2 < static_cast<int>(g.size()) && g[a + 1] <= s) ++a;
    w = (s - g[a]) / (g[a + 1] - g[a]);
  };
  int a = 0, b = 0;
  double wa = 0, wb = 0;
  bracket(g1, x, a, wa);
  bracket(g2, v, b, wb);
  const std::size_t n2 = g2.size();
  auto at = [&](int i, int j) { return table[i * n2 + j]; };
  return (1 - wa) * ((1 - wb) * at(a, b) + wb * at(a, b + 1)) +
         wa * ((1 - wb) * at(a + 1, b) + wb * at(a + 1, b + 1));
}

TEST(DpPolicy, GridsAreSymmetricLogarithmicAndActionsIncludeZero) {
  const std::vector<double> g = dp_grid(40.0, 700, 1e-4);
  ASSERT_EQ(g.size(), 700u);
  EXPECT_EQ(g.front(), -40.0);
  EXPECT_EQ(g.back(), 40.0);
  EXPECT_NEAR(g[350], 40.0 * 1e-4, 1e-15);
  for (int k = 0; k + 1 < 700; ++k) EXPECT_LT(g[k], g[k + 1]);
  for (int k = 0; k < 350; ++k) EXPECT_EQ(g[k], -g[699 - k]);
  // Log spacing: a constant ratio on each half.
  EXPECT_NEAR(g[400] / g[399], g[600] / g[599], 1e-9);
  const std::vector<double> u = dp_actions(-0.083, 0.083, 41);
  ASSERT_EQ(u.size(), 41u);
  EXPECT_EQ(u[20], 0.0);
  EXPECT_EQ(u.front(), -0.083);
  EXPECT_EQ(u.back(), 0.083);
  // Asymmetric bounds (a failed thruster): the action nearest 0 becomes exactly 0.
  const std::vector<double> w = dp_actions(-0.083, 0.0415, 41);
  EXPECT_EQ(std::count(w.begin(), w.end(), 0.0), 1);
}

TEST(DpPolicy, MatchesAPlainBackwardRecursion) {
  // The paper's steps 1-5 written out naively (next states, interpolation, min over actions) on a
  // small problem; the precomputed, row-blended, threaded kernel must pick the same actions
  // wherever the best action is clear (ties may go either way).
  const DpProblem p = Small();
  const std::vector<double> g1 = dp_grid(p.state1_max, p.points, p.smallest_fraction);
  const std::vector<double> g2 = dp_grid(p.state2_max, p.points, p.smallest_fraction);
  const std::vector<double> u = dp_actions(p.action_min, p.action_max, p.actions);
  const std::size_t n = p.points;
  std::vector<double> value(n * n, 0.0), next(n * n);
  std::vector<int> best(n * n, 0);
  std::vector<double> margin(n * n, 0.0);
  for (int stage = 0; stage < 4; ++stage) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        double first = std::numeric_limits<double>::infinity(), second = first;
        for (int k = 0; k < p.actions; ++k) {
          const double x = g1[i] + g2[j] + 0.5 * u[k], v = g2[j] + u[k];  // exact next state
          const double total = 0.5 * p.r * u[k] * u[k] + Interpolate(g1, g2, value, x, v);
          if (total < first) {
            second = first;
            first = total;
            best[i * n + j] = k;
          } else if (total < second) {
            second = total;
          }
        }
        next[i * n + j] = 0.5 * (p.q1 * g1[i] * g1[i] + p.q2 * g2[j] * g2[j]) + first;
        margin[i * n + j] = second - first;
      }
    }
    value.swap(next);
  }
  const DpPolicy policy = dp_policy(p, 3);
  int compared = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (margin[i * n + j] < 1e-4) continue;
      ++compared;
      EXPECT_EQ(policy.at(i, j), static_cast<float>(u[best[i * n + j]])) << i << "," << j;
    }
  }
  EXPECT_GT(compared, 50);
}

TEST(DpPolicy, ThreadCountDoesNotChangeTheResult) {
  DpProblem p = Small();
  p.points = 60;
  p.actions = 11;
  p.horizon_s = 30.0;
  EXPECT_EQ(dp_policy(p, 1).table(), dp_policy(p, 3).table());
}

TEST(DpPolicy, PushesTowardTheOriginWithOddSymmetry) {
  // Paper 2's position channel (Table 2) on a coarser grid: far away and at rest the policy
  // thrusts at the bound toward the target; states and actions mirrored give mirrored actions.
  DpProblem p;
  p.name = "position";
  p.points = 200;
  p.gain = 1.0 / 4.16;
  p.action_max = 2.0 * std::sqrt(3.0) * 0.024;
  p.action_min = -p.action_max;
  p.q1 = 0.03e-4;
  p.q2 = 21e-4;
  p.horizon_s = 500.0;
  const DpPolicy policy = dp_policy(p);
  EXPECT_LT(policy.action(20.0, 0.0), 0.0);
  EXPECT_GT(policy.action(-20.0, 0.0), 0.0);
  EXPECT_EQ(policy.action(0.0, 0.0), 0.0);  // inside the dead zone
  // Moving fast toward the target from close by: brake.
  EXPECT_GT(policy.action(1.0, -1.0), 0.0);
  int mirrored = 0, total = 0;
  for (int i = 0; i < p.points; ++i) {
    for (int j = 0; j < p.points; ++j) {
      ++total;
      mirrored += policy.at(i, j) == -policy.at(p.points - 1 - i, p.points - 1 - j);
    }
  }
  EXPECT_GT(mirrored, 0.99 * total);
}

TEST(DpPolicy, AttitudeCostVanishesAtWholeTurnsOnly) {
  // A turn of 2 pi costs nothing (e = 2 sin(theta / 2)), so from just short of a full turn the
  // policy finishes the turn instead of unwinding it; half a turn is the worst place to be.
  DpProblem p;
  p.name = "attitude";
  p.points = 200;
  p.state1_max = 400.0 * M_PI / 180.0;
  p.state2_max = 2.6;
  p.gain = 1.0 / 0.023;
  p.action_max = 2.0 * 0.024 * 0.0965;
  p.action_min = -p.action_max;
  p.q1 = 0.1;
  p.q2 = 0.5;
  p.angle = true;
  p.horizon_s = 200.0;
  const DpPolicy policy = dp_policy(p);
  EXPECT_LT(policy.action(0.5, 0.0), 0.0);                // back toward 0
  EXPECT_GT(policy.action(2.0 * M_PI - 0.5, 0.0), 0.0);   // on to 2 pi
  EXPECT_LT(policy.action(-2.0 * M_PI + 0.5, 0.0), 0.0);  // on to -2 pi
  EXPECT_LT(policy.action(M_PI - 0.3, 0.0), 0.0);         // upside down is no goal: back to 0
  // Eq. 18 as printed, e = sin(theta), is zero at half a turn too: there the policy makes the
  // upside-down attitude a second goal and pushes on to pi.
  p.angle_error = AngleError::kSine;
  const DpPolicy printed = dp_policy(p);
  EXPECT_GT(printed.action(M_PI - 0.3, 0.0), 0.0);
  EXPECT_LT(printed.action(0.3, 0.0), 0.0);
}

TEST(DpPolicy, CacheStoresReloadsAndRejectsDamagedFiles) {
  const testing::TempDir dir;
  const DpProblem p = Small();
  bool loaded = true;
  const DpPolicy first = cached_dp_policy(p, dir.File("cache"), 0, {}, &loaded);
  EXPECT_FALSE(loaded);
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir.File("cache")))
    files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_THAT(files[0].filename().string(), ::testing::StartsWith("dp-small-"));
  const DpPolicy second = cached_dp_policy(p, dir.File("cache"), 0, {}, &loaded);
  EXPECT_TRUE(loaded);
  EXPECT_EQ(first.table(), second.table());
  EXPECT_EQ(first.grid1(), second.grid1());
  // One flipped byte: the checksum fails, the policy is computed again and the file rewritten.
  std::string bytes = testing::ReadBytes(files[0]);
  bytes[bytes.size() / 2] ^= 0x5a;
  std::ofstream(files[0], std::ios::binary) << bytes;
  const DpPolicy third = cached_dp_policy(p, dir.File("cache"), 0, {}, &loaded);
  EXPECT_FALSE(loaded);
  EXPECT_EQ(first.table(), third.table());
  cached_dp_policy(p, dir.File("cache"), 0, {}, &loaded);
  EXPECT_TRUE(loaded);
  // Another parameter, another file; a truncated file is not trusted either.
  DpProblem q = p;
  q.r = 0.3;
  cached_dp_policy(q, dir.File("cache"), 0, {}, &loaded);
  EXPECT_FALSE(loaded);
  EXPECT_NE(p.key(), q.key());
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.File("cache"))) {
    (void)e;
    ++count;
  }
  EXPECT_EQ(count, 2);
  std::filesystem::resize_file(files[0], 100);
  cached_dp_policy(p, dir.File("cache"), 0, {}, &loaded);
  EXPECT_FALSE(loaded);
  // An unwritable cache folder only costs the write.
  const DpPolicy uncached = cached_dp_policy(p, "/proc/thrustspace-no-such-dir", 0, {}, &loaded);
  EXPECT_FALSE(loaded);
  EXPECT_EQ(uncached.table(), first.table());
}

// Issue 25 item 13: a forged file with a recomputed checksum is still not trusted when its values
// are not what the problem computes to (NaN or out-of-range actions, other grids); a device or a
// file of the wrong size is never read.
TEST(DpPolicy, ForgedCacheWithAValidChecksumIsNotTrusted) {
  const testing::TempDir dir;
  const DpProblem p = Small();
  bool loaded = true;
  const DpPolicy fresh = cached_dp_policy(p, dir.File("cache"), 0, {}, &loaded);
  std::filesystem::path file;
  for (const auto& e : std::filesystem::directory_iterator(dir.File("cache"))) file = e.path();
  const std::string good = testing::ReadBytes(file);
  const auto fnv1a = [](const std::string& bytes) {
    std::uint64_t h = 1469598103934665603ull;
    for (std::size_t i = 0; i < bytes.size() - 8; ++i) {
      h ^= static_cast<unsigned char>(bytes[i]);
      h *= 1099511628211ull;
    }
    return h;
  };
  const std::size_t n = static_cast<std::size_t>(p.points);
  const std::size_t table_at = good.size() - 8 - 4 * n * n;
  const std::size_t grid_at = table_at - 16 * n;
  const auto forge = [&](std::size_t at, const void* value, std::size_t size) {
    std::string bytes = good;
    std::memcpy(bytes.data() + at, value, size);
    const std::uint64_t sum = fnv1a(bytes);
    std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  };
  const float nan = std::numeric_limits<float>::quiet_NaN(), huge = 3e38f;
  const double shifted = 1.5 * p.state1_max;
  for (const auto& [what, at, value, size] :
       std::vector<std::tuple<const char*, std::size_t, const void*, std::size_t>>{
           {"NaN action", table_at + 4 * 5, &nan, 4},
           {"3e38 action", table_at, &huge, 4},
           {"moved grid point", grid_at, &shifted, 8}}) {
    SCOPED_TRACE(what);
    forge(at, value, size);
    const DpPolicy again = cached_dp_policy(p, dir.File("cache"), 0, {}, &loaded);
    EXPECT_FALSE(loaded);
    EXPECT_EQ(again.table(), fresh.table());
  }
  // The untouched file is trusted (so the checks above are what refused the forgeries).
  std::ofstream(file, std::ios::binary | std::ios::trunc) << good;
  cached_dp_policy(p, dir.File("cache"), 0, {}, &loaded);
  EXPECT_TRUE(loaded);
  // A cache entry that is a device is not read (it would never end).
  std::filesystem::remove(file);
  std::filesystem::create_symlink("/dev/zero", file);
  const DpPolicy beside_zero = cached_dp_policy(p, dir.File("cache"), 0, {}, &loaded);
  EXPECT_FALSE(loaded);
  EXPECT_EQ(beside_zero.table(), fresh.table());
}

TEST(DpPolicy, BadParametersNameTheField) {
  DpProblem p = Small();
  p.points = 9;
  EXPECT_THAT([&] { dp_policy(p); },
              ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("points")));
  p = Small();
  p.action_min = 0.1;
  EXPECT_THAT([&] { dp_policy(p); },
              ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("action_min")));
  // Resource guards: a grid whose tables would not fit, a horizon that would take hours.
  p = Small();
  p.points = 4000;
  p.actions = 41;
  EXPECT_THAT([&] { dp_policy(p); },
              ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("400 MB")));
  p = Small();
  p.points = 1400;
  p.actions = 41;
  p.horizon_s = 5000.0;
  EXPECT_THAT([&] { dp_policy(p); },
              ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("shorter horizon")));
  p = Small();
  p.r = 0.0;
  EXPECT_THAT([&] { dp_policy(p); },
              ::testing::ThrowsMessage<geom::InputError>(::testing::HasSubstr("r")));
}

// Two callers that need the same missing policy compute it once: the second waits on the first's
// lock file and reads its entry (the tests' six-DoF runs share one cache across processes). Which
// one computes depends on the schedule; that exactly one does, does not. The lock file is gone
// afterwards.
TEST(DpPolicy, ConcurrentCallersComputeAMissingPolicyOnce) {
  const testing::TempDir dir;
  DpProblem p = Small();
  p.points = 300;
  bool loaded[2] = {true, true};
  std::vector<float> tables[2];
  {
    std::vector<std::thread> callers;
    for (int k = 0; k < 2; ++k) {
      callers.emplace_back([&, k] {
        tables[k] = cached_dp_policy(p, dir.File("cache"), 1, {}, &loaded[k]).table();
      });
    }
    for (std::thread& t : callers) t.join();
  }
  EXPECT_EQ(int(loaded[0]) + int(loaded[1]), 1);
  EXPECT_EQ(tables[0], tables[1]);
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.File("cache"))) {
    EXPECT_EQ(e.path().extension(), ".bin") << e.path();
    ++entries;
  }
  EXPECT_EQ(entries, 1);
}

}  // namespace
}  // namespace thrustspace::alloc::sim
