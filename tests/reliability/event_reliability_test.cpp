// Reliability over failure events (issue 20 item 6): the event BDD against brute-force
// enumeration of every joint outcome (each thruster nominal, off, stuck on or degraded as
// competing risks; each group failed or not), activity decided by the exact redundancy test.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "geom/failure_events.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"
#include "geom/redundancy.h"
#include "reliability/layout_reliability.h"

namespace thrustspace::reliability {
namespace {

using geom::FailureMode;

geom::Layout RandomEventLayout(std::mt19937& rng) {
  std::uniform_int_distribution<int> small(-2, 2);
  geom::Layout layout;
  layout.source = "random";
  layout.mission.duration_s = 2e4;
  for (int i = 0; i < 6; ++i) {
    geom::Thruster t;
    t.id = std::to_string(i + 1);
    // Six columns around the axes, perturbed, so that the layout is active and some subsets are.
    Eigen::Vector3d arm = Eigen::Vector3d::Zero();
    arm[i / 2] = i % 2 == 0 ? 1.0 : -1.0;
    arm += 0.5 * Eigen::Vector3d(small(rng), small(rng), small(rng));
    t.torque_arm_m = arm;
    t.max_thrust_N = 1.0;
    t.min_thrust_N = i % 3 == 0 ? -1.0 : 0.0;
    t.failure_rate_per_s = 1e-5 * (1 + i % 3);
    t.failure_modes = {{FailureMode::kOff, t.failure_rate_per_s}};
    if (i % 2 == 0) t.failure_modes.push_back({FailureMode::kOn, 4e-6 * (1 + i)});
    if (i == 3) {
      t.failure_modes.push_back({FailureMode::kDegraded, 7e-6});
      t.degraded_fraction = 0.5;
    }
    layout.thrusters.push_back(t);
  }
  // Every stuck-on jet (0, 2, 4) sits in an isolating group; one pod overlaps them.
  layout.failure_groups.push_back({"M1", "manifold", {0, 1}, 2e-6, true, ""});
  layout.failure_groups.push_back({"M2", "manifold", {2, 3, 4}, 3e-6, true, ""});
  layout.failure_groups.push_back({"pod", "pod", {1, 4, 5}, 1e-6, false, ""});
  return layout;
}

// P(inactive) by enumerating every joint outcome.
double BruteForceUnreliability(const geom::Layout& layout, double t) {
  const int n = layout.size();
  const int groups = static_cast<int>(layout.failure_groups.size());
  // Per thruster: probabilities of nominal, off, on, degraded.
  std::vector<std::array<double, 4>> p(n);
  for (int i = 0; i < n; ++i) {
    double total = 0.0;
    for (const auto& m : layout.thrusters[i].failure_modes) total += *m.failure_rate_per_s;
    const double failed = -std::expm1(-total * t);
    p[i] = {1.0 - failed, 0.0, 0.0, 0.0};
    for (const auto& m : layout.thrusters[i].failure_modes) {
      p[i][1 + static_cast<int>(m.mode)] = *m.failure_rate_per_s / total * failed;
    }
  }
  std::map<uint64_t, bool> inactive;
  const auto is_inactive = [&](uint64_t mask) {
    auto it = inactive.find(mask);
    if (it != inactive.end()) return it->second;
    std::vector<int> failed;
    for (int i = 0; i < n; ++i) {
      if ((mask >> i) & 1) failed.push_back(i);
    }
    const bool out = !geom::redundancy(layout, geom::Space::kTorque, failed).positively_spanning;
    inactive[mask] = out;
    return out;
  };
  double total = 0.0;
  std::vector<int> state(n, 0);
  const int outcomes = static_cast<int>(std::pow(4, n));
  for (int code = 0; code < outcomes; ++code) {
    int c = code;
    double probability = 1.0;
    for (int i = 0; i < n; ++i, c /= 4) {
      state[i] = c % 4;
      probability *= p[i][state[i]];
    }
    if (probability == 0.0) continue;
    for (int g_mask = 0; g_mask < (1 << groups); ++g_mask) {
      double pg = probability;
      uint64_t off = 0;
      for (int g = 0; g < groups; ++g) {
        const double q = -std::expm1(-*layout.failure_groups[g].failure_rate_per_s * t);
        const bool failed = (g_mask >> g) & 1;
        pg *= failed ? q : 1.0 - q;
        if (failed) {
          for (int i : layout.failure_groups[g].thrusters) off |= uint64_t{1} << i;
        }
      }
      for (int i = 0; i < n; ++i) {
        if (state[i] == 1) off |= uint64_t{1} << i;
        if (state[i] == 2) {  // stuck on: its valve closes its manifold
          for (int j : layout.failure_groups[geom::isolating_group(layout, i)].thrusters)
            off |= uint64_t{1} << j;
        }
      }
      if (is_inactive(off)) total += pg;
    }
  }
  return total;
}

TEST(EventReliability, BddEqualsBruteForceOverEveryJointOutcome) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 6; ++trial) {
    const geom::Layout layout = RandomEventLayout(rng);
    ASSERT_TRUE(layout.has_failure_events());
    ReliabilityOptions options;
    options.curve_points = 3;
    const LayoutReliability r = layout_reliability(layout, options);
    EXPECT_TRUE(r.over_events);
    EXPECT_EQ(r.method, "cut-sets over events");
    for (const auto& [t, value] : r.curve) {
      const double brute = BruteForceUnreliability(layout, t);
      EXPECT_NEAR(1.0 - value, brute, 1e-12 + 1e-9 * brute) << "trial " << trial << " t " << t;
    }
    EXPECT_NEAR(r.layout_unreliability, BruteForceUnreliability(layout, 2e4),
                1e-15 + 1e-9 * r.layout_unreliability);
    // Importance per event: 14 events (6 off, 3 on, 1 degraded, 3 groups... ) all listed; the
    // degraded mode changes no activity, so its importance is 0.
    ASSERT_EQ(r.event_importance.size(), 13u);
    for (const EventImportance& e : r.event_importance) {
      if (e.event == "4:degraded") {
        EXPECT_EQ(e.birnbaum, 0.0);
      }
    }
  }
}

// The Shuttle-like layout: manifolds and pods ranked with the jets.
TEST(EventReliability, ShuttleLikeLayoutRanksPodsAndManifolds) {
  const geom::Layout layout =
      geom::load_layout(std::string(THRUSTSPACE_LAYOUTS_DIR) + "/shuttle-rcs-like.json");
  ReliabilityOptions options;
  options.curve_points = 0;
  const LayoutReliability r = layout_reliability(layout, options);
  EXPECT_EQ(r.event_importance.size(), 100u);
  EXPECT_GT(r.layout_reliability, 0.0);
  EXPECT_LT(r.layout_reliability, 1.0);
  // The pods take many jets at once: they lead the ranking.
  EXPECT_TRUE(r.event_importance.front().event.starts_with("group:"))
      << r.event_importance.front().event;
}

TEST(EventReliability, StuckOnWithoutAValveAndMissingRatesAreNamed) {
  std::mt19937 rng(2);
  geom::Layout layout = RandomEventLayout(rng);
  layout.failure_groups[0].isolates = false;
  try {
    layout_reliability(layout, {});
    FAIL();
  } catch (const geom::InputError& e) {
    EXPECT_EQ(e.field(), "thrusters[0].failure_modes[1]");
  }
  layout = RandomEventLayout(rng);
  layout.failure_groups[2].failure_rate_per_s.reset();
  try {
    layout_reliability(layout, {});
    FAIL();
  } catch (const geom::InputError& e) {
    EXPECT_EQ(e.field(), "failure_groups[2].failure_rate_per_s");
  }
}

}  // namespace
}  // namespace thrustspace::reliability
