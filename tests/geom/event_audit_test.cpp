#include "geom/event_audit.h"

#include <gtest/gtest.h>

#include <atomic>
#include <random>

#include "geom/attainable_set.h"
#include "geom/audit.h"
#include "geom/failure_events.h"
#include "geom/input_error.h"
#include "geom/parallel.h"
#include "geom/polytope_check.h"
#include "geom/redundancy.h"
#include "layout_builders.h"

namespace thrustspace::geom {
namespace {

// `per_axis` one-sided jets on each of the torque directions +x, -x, +y, -y, +z, -z (matrix form,
// unit arms), ids "+x1", "-x1", ...; the max thrust of each jet from `max`.
Layout AxisLayout(int per_axis, double max = 1.0) {
  Layout layout;
  layout.name = "axes";
  layout.source = "axes";
  const char* names[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  for (int a = 0; a < 6; ++a) {
    for (int k = 0; k < per_axis; ++k) {
      Thruster t;
      t.id = std::string(names[a]) + std::to_string(k + 1);
      Eigen::Vector3d arm = Eigen::Vector3d::Zero();
      arm[a / 2] = a % 2 == 0 ? 1.0 : -1.0;
      t.torque_arm_m = arm;
      t.max_thrust_N = max;
      layout.thrusters.push_back(t);
    }
  }
  return layout;
}

void AddModes(Layout& layout, const std::string& id, std::vector<FailureMode> modes) {
  Thruster& t = layout.thrusters[layout.index_of(id)];
  t.failure_modes.clear();
  for (FailureMode m : modes) t.failure_modes.push_back({m, std::nullopt});
}

int Group(Layout& layout, const std::string& id, const std::vector<std::string>& members,
          bool isolates) {
  FailureGroup g;
  g.id = id;
  g.kind = "manifold";
  for (const std::string& m : members) g.thrusters.push_back(layout.index_of(m));
  std::sort(g.thrusters.begin(), g.thrusters.end());
  g.isolates = isolates;
  layout.failure_groups.push_back(g);
  return static_cast<int>(layout.failure_groups.size()) - 1;
}

std::vector<std::string> Names(const Layout& layout, const EventAuditSummary& s,
                               const std::vector<int>& combination) {
  return combination_names(layout, s.events, combination);
}

TEST(FailureEvents, BadNamesAreInputErrors) {
  Layout layout = AxisLayout(1);
  layout.thrusters[0].degraded_fraction = 0.5;
  Group(layout, "M1", {"+x1"}, true);
  EXPECT_THROW(parse_failure_events(layout, "nope", "--fail"), InputError);
  EXPECT_THROW(parse_failure_events(layout, "+x1:sideways", "--fail"), InputError);
  EXPECT_THROW(parse_failure_events(layout, "group:M9", "--fail"), InputError);
  EXPECT_THROW(parse_failure_events(layout, "+x1,+x1:off", "--fail"), InputError);
  EXPECT_THROW(parse_failure_events(layout, "+x1:on,+x1:degraded", "--fail"), InputError);
  EXPECT_THROW(parse_failure_events(layout, "-x1:degraded", "--fail"), InputError);
  const auto ok = parse_failure_events(layout, "+x1:degraded,group:M1", "--fail");
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_EQ(event_name(layout, ok[0]), "+x1:degraded");
  EXPECT_EQ(event_name(layout, ok[1]), "group:M1");
  const FailureEffect effect = failure_effect(layout, ok);
  EXPECT_EQ(effect.failed, std::vector<int>{0}) << "the group's off wins over degraded";
  EXPECT_TRUE(effect.degraded.empty());
}

TEST(FailureEvents, ParsesTheContractsExample) {
  Layout layout = AxisLayout(1);
  Group(layout, "M2", {"-y1", "+z1"}, false);
  layout.thrusters[2].id = "3";
  const auto events = parse_failure_events(layout, "3:on,group:M2", "--fail");
  ASSERT_EQ(events.size(), 2u);
  const FailureEffect effect = failure_effect(layout, events);
  EXPECT_EQ(effect.stuck_on, std::vector<int>{2});
  EXPECT_EQ(effect.failed, (std::vector<int>{3, 4}));
}

// A stuck-on +x jet against one -x jet of the same thrust: the partner cancels it exactly, with
// nothing to spare (zero torque only on the boundary); twice the thrust leaves a unit margin.
TEST(EventAudit, StuckOnJetThatItsPartnerExactlyCancels) {
  for (double partner : {1.0, 2.0}) {
    Layout layout = AxisLayout(1);
    layout.thrusters[layout.index_of("-x1")].max_thrust_N = partner;
    AttainableSetOptions set;
    set.stuck_on = {layout.index_of("+x1")};
    set.sphere_radius = 0.5;
    const AttainableSet ams = attainable_set(layout, set);
    // x in [1 - partner, 1], y, z in [-1, 1].
    EXPECT_EQ(ams.volume, partner * 4.0);
    EXPECT_EQ(ams.origin_interior, partner > 1.0);
    EXPECT_EQ(ams.inscribed_radius, partner > 1.0 ? 1.0 : 0.0);
    EXPECT_EQ(ams.sphere_covered, partner > 1.0);
    EXPECT_TRUE(check_attainable_set(layout, set).ok())
        << check_attainable_set(layout, set).message;

    AddModes(layout, "+x1", {FailureMode::kOff, FailureMode::kOn});
    EventAuditOptions options;
    options.max_events = 1;
    options.sphere_radius = 0.5;
    std::vector<EventRecord> records;
    options.on_records = [&](const std::vector<EventRecord>& r) {
      records.insert(records.end(), r.begin(), r.end());
    };
    const EventAuditSummary s = event_audit(layout, options);
    ASSERT_EQ(s.events.size(), 7u);  // +x1 off and on, five more jets off
    ASSERT_EQ(records.size(), 8u);
    const EventRecord& stuck = records[2];
    EXPECT_EQ(Names(layout, s, stuck.events), std::vector<std::string>{"+x1:on"});
    EXPECT_EQ(stuck.active, partner > 1.0);
    EXPECT_EQ(stuck.inscribed_radius, partner > 1.0 ? 1.0 : 0.0);
    EXPECT_EQ(stuck.covered, partner > 1.0);
    EXPECT_EQ(s.exact_fallbacks, partner > 1.0 ? 0u : 1u) << "zero torque on the boundary";
    // Every single jet off leaves an axis one-sided: nothing survives one event.
    EXPECT_EQ(s.fault_tolerance.level, 0);
  }
}

// Three jets per direction: any two single-jet losses leave every direction a jet, but two of the
// +y jets share a pod, so the pod and the third +y jet take +y away.
TEST(EventAudit, PodLossDefeatsALayoutThatSurvivesAnyTwoJetLosses) {
  Layout layout = AxisLayout(3);
  EventAuditOptions options;
  options.max_events = 2;
  options.sphere_radius = 0.5;
  const EventAuditSummary jets = event_audit(layout, options);
  EXPECT_EQ(redundancy(layout, Space::kTorque).level, 2);
  EXPECT_EQ(jets.fault_tolerance.level, 2);
  EXPECT_FALSE(jets.fault_tolerance.counterexample);

  Group(layout, "aft", {"+y1", "+y2", "-z1"}, false);
  const EventAuditSummary pods = event_audit(layout, options);
  EXPECT_EQ(pods.events.size(), 19u);
  EXPECT_EQ(pods.combinations_by_size, (std::vector<uint64_t>{1, 19, 171}));
  EXPECT_EQ(pods.fault_tolerance.level, 1);
  ASSERT_TRUE(pods.fault_tolerance.counterexample);
  EXPECT_EQ(Names(layout, pods, *pods.fault_tolerance.counterexample),
            (std::vector<std::string>{"+y3", "group:aft"}));
  // Of the 171 pairs, only {+y3, aft} loses +y.
  EXPECT_EQ((*pods.covered_by_size)[2], 170u);
}

// A +x jet stuck on against a -x side that can only just cancel it is catastrophic; closing its
// manifold's valve turns it into the loss of the manifold, which the layout tolerates.
TEST(EventAudit, IsolatingValveTurnsACatastrophicStuckOnIntoAToleratedGroupLoss) {
  for (bool isolates : {false, true}) {
    Layout layout = AxisLayout(2);
    AddModes(layout, "+x1", {FailureMode::kOn});
    // -x: 1 N in all, so a stuck +x1 (1 N) leaves zero torque on the boundary.
    layout.thrusters[layout.index_of("-x1")].max_thrust_N = 0.5;
    layout.thrusters[layout.index_of("-x2")].max_thrust_N = 0.5;
    Group(layout, "M1", {"+x1", "+y1"}, isolates);
    EventAuditOptions options;
    options.max_events = 1;
    options.sphere_radius = 0.25;
    std::vector<EventRecord> records;
    options.on_records = [&](const std::vector<EventRecord>& r) {
      records.insert(records.end(), r.begin(), r.end());
    };
    const EventAuditSummary s = event_audit(layout, options);
    const EventRecord& stuck = records[1];
    ASSERT_EQ(Names(layout, s, stuck.events), std::vector<std::string>{"+x1:on"});
    EXPECT_EQ(stuck.covered, isolates);
    EXPECT_EQ(stuck.isolated, isolates ? std::vector<int>{0} : std::vector<int>{});
    if (isolates) {
      EXPECT_EQ(stuck.unisolated_radius, 0.0);
      // The manifold's loss: x in [-1, 1] (+x2, and -x1 + -x2 at 0.5 N), y in [-2, 1] (+y2).
      EXPECT_EQ(stuck.inscribed_radius, 1.0);
    }
    EXPECT_EQ(s.fault_tolerance.level, isolates ? 1 : 0);
  }
}

TEST(EventAudit, InhibitModeDropsTheRedundancyLevel) {
  Layout layout = AxisLayout(3);
  InhibitMode docking;
  docking.id = "docking";
  docking.inhibited = {layout.index_of("+x1")};
  layout.modes.push_back(docking);
  EventAuditOptions options;
  options.max_events = 3;
  const EventAuditSummary nominal = event_audit(layout, options);
  EXPECT_EQ(nominal.fault_tolerance.level, 2);
  EXPECT_EQ(Names(layout, nominal, *nominal.fault_tolerance.counterexample),
            (std::vector<std::string>{"+x1", "+x2", "+x3"}));
  EXPECT_EQ(nominal.worst_by_size[0].redundancy_level, 2);
  options.mode = 0;
  const EventAuditSummary mode = event_audit(layout, options);
  EXPECT_EQ(mode.worst_by_size[0].redundancy_level, 1);
  EXPECT_EQ(mode.fault_tolerance.level, 1);
  EXPECT_EQ(mode.events.size(), 17u) << "the inhibited jet cannot fail";
  EXPECT_EQ(Names(layout, mode, *mode.fault_tolerance.counterexample),
            (std::vector<std::string>{"+x2", "+x3"}));
}

// With off events only, the event audit is the subset audit.
TEST(EventAudit, OffEventsEqualTheSubsetAudit) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Layout layout = testing::RandomLatticeLayout(rng, 6, 10, [](Thruster& t, auto& r) {
      t.max_thrust_N = std::uniform_int_distribution<int>(1, 3)(r);
      t.min_thrust_N = std::uniform_int_distribution<int>(0, 1)(r) == 0 ? 0.0 : -1.0;
    });
    AuditOptions a;
    a.max_failures = 3;
    a.sphere_radius = 1.0;
    std::vector<SubsetRecord> subsets;
    a.on_records = [&](const std::vector<SubsetRecord>& r) {
      subsets.insert(subsets.end(), r.begin(), r.end());
    };
    audit(layout, a);
    EventAuditOptions e;
    e.max_events = 3;
    e.sphere_radius = 1.0;
    std::vector<EventRecord> events;
    e.on_records = [&](const std::vector<EventRecord>& r) {
      events.insert(events.end(), r.begin(), r.end());
    };
    const EventAuditSummary s = event_audit(layout, e);
    ASSERT_EQ(events.size(), subsets.size());
    const SubsetRecord& nominal = subsets[0];
    for (std::size_t k = 0; k < events.size(); ++k) {
      uint64_t mask = 0;
      for (int x : events[k].events) mask |= uint64_t{1} << s.events[x].index;
      ASSERT_EQ(mask, subsets[k].failed) << "the same order";
      EXPECT_EQ(events[k].active, subsets[k].active);
      EXPECT_EQ(events[k].redundancy_level, subsets[k].redundancy_level);
      EXPECT_EQ(events[k].covered, subsets[k].covered);
      EXPECT_NEAR(events[k].inscribed_radius, subsets[k].inscribed_radius,
                  1e-9 * nominal.inscribed_radius + 1e-300);
      EXPECT_NEAR(events[k].ams_volume, subsets[k].ams_volume, 1e-9 * nominal.ams_volume + 1e-300);
    }
  }
}

// Random layouts with random modes and groups: every record equals the exact per-combination path.
TEST(EventAudit, FastRecordsEqualTheExactPathOnRandomLayoutsWithGroups) {
  std::mt19937 rng(11);
  int checked = 0, stuck_cases = 0, isolated_cases = 0;
  for (int trial = 0; trial < 12; ++trial) {
    Layout layout = testing::RandomLatticeLayout(rng, 6, 9, [](Thruster& t, auto& r) {
      t.max_thrust_N = std::uniform_int_distribution<int>(1, 3)(r);
      t.min_thrust_N = std::uniform_int_distribution<int>(0, 2)(r) == 0 ? -1.0 : 0.0;
    });
    const int n = layout.size();
    for (Thruster& t : layout.thrusters) {
      const int pick = std::uniform_int_distribution<int>(0, 3)(rng);
      t.failure_modes = {{FailureMode::kOff, std::nullopt}};
      if (pick >= 1) t.failure_modes.push_back({FailureMode::kOn, std::nullopt});
      if (pick >= 2) {
        t.failure_modes.push_back({FailureMode::kDegraded, std::nullopt});
        t.degraded_fraction = pick == 2 ? 0.5 : 0.3;
      }
    }
    // Two disjoint groups (the first isolates) and one overlapping the first.
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    const auto make = [&](const std::string& id, std::vector<int> members, bool isolates) {
      FailureGroup g;
      g.id = id;
      g.kind = "pod";
      std::sort(members.begin(), members.end());
      g.thrusters = members;
      g.isolates = isolates;
      layout.failure_groups.push_back(g);
    };
    make("A", {order[0], order[1]}, true);
    make("B", {order[2], order[3], order[4]}, true);
    make("C", {order[1], order[5]}, false);
    EventAuditOptions options;
    options.max_events = 2;
    options.sphere_radius = 0.75;
    std::vector<EventRecord> records;
    options.on_records = [&](const std::vector<EventRecord>& r) {
      records.insert(records.end(), r.begin(), r.end());
    };
    const EventAuditSummary s = event_audit(layout, options);
    const std::vector<uint64_t> counts = event_combination_counts(s.events, 2);
    ASSERT_EQ(records.size(), counts[0] + counts[1] + counts[2]);
    const EventRecord nominal = exact_event_record(layout, options, s.events, {});
    for (const EventRecord& r : records) {
      const EventRecord exact = exact_event_record(layout, options, s.events, r.events);
      const std::string diff =
          compare_event_records(r, exact, nominal.ams_volume, nominal.inscribed_radius);
      ASSERT_TRUE(diff.empty()) << "trial " << trial << " combination "
                                << ::testing::PrintToString(Names(layout, s, r.events)) << ": "
                                << diff;
      ++checked;
      for (int k : r.events) stuck_cases += s.events[k].mode == FailureMode::kOn ? 1 : 0;
      isolated_cases += r.isolated.empty() ? 0 : 1;
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(stuck_cases, 100);
  EXPECT_GT(isolated_cases, 10);
}

// The subset audit with a jet stuck on throughout (AuditOptions::stuck_on, the exact per-subset
// path) against the event audit's fast path for the same events: that jet's stuck-on event with
// every combination of at most two other jets off (no isolation).
TEST(StuckOnAudit, EqualsTheEventAuditOfTheStuckEventWithJetsOff) {
  std::mt19937 rng(23);
  int compared = 0, inactive = 0;
  for (int trial = 0; trial < 8; ++trial) {
    Layout layout = testing::RandomLatticeLayout(rng, 7, 9, [](Thruster& t, auto& r) {
      t.max_thrust_N = std::uniform_int_distribution<int>(1, 3)(r);
      t.min_thrust_N = std::uniform_int_distribution<int>(0, 2)(r) == 0 ? -1.0 : 0.0;
    });
    const int n = layout.size();
    const int stuck = std::uniform_int_distribution<int>(0, n - 1)(rng);
    for (Thruster& t : layout.thrusters) t.failure_modes = {{FailureMode::kOff, std::nullopt}};
    layout.thrusters[stuck].failure_modes = {{FailureMode::kOn, std::nullopt}};

    AuditOptions audit_options;
    audit_options.stuck_on = {stuck};
    audit_options.max_failures = 2;
    audit_options.sphere_radius = 0.5;
    audit_options.tolerate = 1;
    std::vector<SubsetRecord> subsets;
    audit_options.on_records = [&](const std::vector<SubsetRecord>& r) {
      subsets.insert(subsets.end(), r.begin(), r.end());
    };
    const AuditSummary summary = audit(layout, audit_options);
    ASSERT_EQ(subsets.size(), 1u + (n - 1) + (n - 1) * (n - 2) / 2);

    EventAuditOptions event_options;
    event_options.max_events = 3;
    event_options.sphere_radius = 0.5;
    event_options.isolation = false;
    std::vector<EventRecord> events;
    event_options.on_records = [&](const std::vector<EventRecord>& r) {
      events.insert(events.end(), r.begin(), r.end());
    };
    const EventAuditSummary s = event_audit(layout, event_options);
    const double nominal_volume = attainable_set(layout).volume;
    for (const SubsetRecord& r : subsets) {
      EXPECT_EQ((r.failed >> stuck) & 1, 0u);
      // The event combination: the stuck event and the jets of the subset off.
      std::vector<int> combination;
      for (std::size_t e = 0; e < s.events.size(); ++e) {
        const FailureEvent& ev = s.events[e];
        if (ev.index == stuck || ((r.failed >> ev.index) & 1)) combination.push_back(int(e));
      }
      const auto match = std::find_if(events.begin(), events.end(), [&](const EventRecord& x) {
        return x.events == combination;
      });
      ASSERT_NE(match, events.end());
      SCOPED_TRACE("trial " + std::to_string(trial) + " subset " + std::to_string(r.failed));
      EXPECT_EQ(r.active, match->active);
      EXPECT_EQ(r.redundancy_level, match->redundancy_level);
      EXPECT_EQ(r.covered, match->covered);
      EXPECT_NEAR(r.ams_volume, match->ams_volume, 1e-9 * nominal_volume);
      EXPECT_NEAR(r.inscribed_radius, match->inscribed_radius, 1e-9);
      inactive += r.active ? 0 : 1;
      ++compared;
    }
    // Minimal cut sets: inactive, every subset one smaller active; the level below the smallest.
    for (const std::vector<int>& cut : summary.minimal_cut_sets) {
      uint64_t mask = 0;
      for (int i : cut) mask |= uint64_t{1} << i;
      for (const SubsetRecord& r : subsets) {
        if (r.failed == mask) {
          EXPECT_FALSE(r.active);
        }
        if ((r.failed & mask) == r.failed && r.failed != mask) {
          EXPECT_TRUE(r.active);
        }
      }
      EXPECT_LE(summary.redundancy_level, static_cast<int>(cut.size()) - 1);
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(inactive, 10);
}

// The pool the audits and sweeps share: each index once, every progress call counted, the first
// exception rethrown on the caller's thread.
TEST(ParallelFor, EachIndexOnceProgressCountedExceptionsRethrown) {
  for (int threads : {0, 1, 3, 64}) {
    std::vector<std::atomic<int>> seen(1000);
    std::size_t calls = 0, last = 0;
    parallel_for(
        seen.size(), threads, [&](std::size_t k) { ++seen[k]; },
        [&](std::size_t done, std::size_t total) {
          ++calls;
          last = std::max(last, done);
          EXPECT_EQ(total, seen.size());
        });
    for (const std::atomic<int>& s : seen) EXPECT_EQ(s.load(), 1);
    EXPECT_EQ(calls, seen.size());
    EXPECT_EQ(last, seen.size());
  }
  EXPECT_THROW(parallel_for(100, 2,
                            [](std::size_t k) {
                              if (k == 37) throw InputError("x", "", "no 37", "37");
                            }),
               InputError);
  parallel_for(0, 4, [](std::size_t) { FAIL(); });
}

TEST(EventAudit, StuckOnSetsAgreeWithTheCornerHull) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Layout layout = testing::RandomLatticeLayout(rng, 4, 8, [](Thruster& t, auto& r) {
      t.max_thrust_N = std::uniform_int_distribution<int>(1, 3)(r);
      t.min_thrust_N = std::uniform_int_distribution<int>(0, 1)(r) == 0 ? -1.0 : 0.0;
    });
    AttainableSetOptions set;
    set.stuck_on = {0};
    if (layout.size() > 5) set.failed = {3};
    const PolytopeCheck check = check_attainable_set(layout, set);
    EXPECT_TRUE(check.ok()) << "trial " << trial << ": " << check.message;
  }
}

TEST(EventAudit, RequiredThrustIsTheExactSizingOverEvents) {
  Layout layout = AxisLayout(2, 2.0);
  AddModes(layout, "+x1", {FailureMode::kOff, FailureMode::kOn});
  EventAuditOptions options;
  options.max_events = 1;
  options.sphere_radius = 0.5;
  options.tolerate = 1;
  const EventAuditSummary s = event_audit(layout, options);
  // Unit thrust: +x1 stuck on leaves x in [-2 + 1, 1 + 1] (radius 1); a jet off, radius 1 too.
  ASSERT_TRUE(s.required_thrust_N);
  EXPECT_EQ(*s.required_thrust_N, 0.5);
  EXPECT_EQ(s.fault_tolerance.level, 1);
}

// EventAuditOptions::mode and geom::layout_in_mode (what --mode does) give the same audit.
TEST(EventAudit, ModeOptionEqualsTheLayoutInThatMode) {
  Layout layout = AxisLayout(3);
  AddModes(layout, "+y1", {FailureMode::kOff, FailureMode::kOn});
  Group(layout, "M1", {"+x1", "+y1", "-z2"}, true);
  Group(layout, "P", {"+x2", "+x3"}, false);
  InhibitMode docking;
  docking.id = "docking";
  docking.inhibited = {layout.index_of("+x1"), layout.index_of("-y3")};
  docking.required_torque_Nm = 0.75;
  layout.modes.push_back(docking);
  EventAuditOptions options;
  options.max_events = 2;
  options.sphere_radius = 0.75;
  options.mode = 0;
  const EventAuditSummary by_option = event_audit(layout, options);
  options.mode.reset();
  const Layout moded = layout_in_mode(layout, "docking", "test");
  EXPECT_EQ(moded.size(), 16);
  EXPECT_EQ(moded.mission.required_torque_Nm, 0.75);
  EXPECT_EQ(moded.failure_groups[0].thrusters.size(), 2u) << "+x1 left M1";
  const EventAuditSummary by_layout = event_audit(moded, options);
  EXPECT_EQ(by_option.combinations_by_size, by_layout.combinations_by_size);
  EXPECT_EQ(by_option.active_by_size, by_layout.active_by_size);
  EXPECT_EQ(by_option.covered_by_size, by_layout.covered_by_size);
  EXPECT_EQ(by_option.fault_tolerance.level, by_layout.fault_tolerance.level);
  for (std::size_t k = 0; k < by_option.worst_by_size.size(); ++k) {
    EXPECT_NEAR(by_option.worst_by_size[k].inscribed_radius,
                by_layout.worst_by_size[k].inscribed_radius, 1e-12);
  }
}

// Force space on a geometric layout (SPHERES-like: twelve jets on a cube's faces).
TEST(EventAudit, ForceSpaceRecordsEqualTheExactPath) {
  Layout layout;
  layout.source = "cube";
  int id = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {1, -1}) {
      for (int k : {1, -1}) {
        Eigen::Vector3d u = Eigen::Vector3d::Zero();
        u[axis] = sign;
        Eigen::Vector3d r = Eigen::Vector3d::Zero();
        r[(axis + 1) % 3] = 0.1 * k;
        r[axis] = -0.1 * sign;
        Thruster t = testing::GeometricThruster(std::to_string(++id), r, u, 0.1);
        t.failure_modes = {{FailureMode::kOff, std::nullopt}, {FailureMode::kOn, std::nullopt}};
        layout.thrusters.push_back(t);
      }
    }
  }
  layout.failure_groups.push_back({"V1", "valve", {0, 1}, std::nullopt, true, ""});
  layout.failure_groups.push_back({"V2", "valve", {4, 6}, std::nullopt, true, ""});
  for (Space space : {Space::kForce, Space::kTorque}) {
    EventAuditOptions options;
    options.space = space;
    options.max_events = 2;
    options.sphere_radius = space == Space::kForce ? 0.05 : 0.005;
    std::vector<EventRecord> records;
    options.on_records = [&](const std::vector<EventRecord>& r) {
      records.insert(records.end(), r.begin(), r.end());
    };
    const EventAuditSummary s = event_audit(layout, options);
    const EventRecord nominal = exact_event_record(layout, options, s.events, {});
    for (const EventRecord& r : records) {
      const std::string diff =
          compare_event_records(r, exact_event_record(layout, options, s.events, r.events),
                                nominal.ams_volume, nominal.inscribed_radius);
      ASSERT_TRUE(diff.empty()) << ::testing::PrintToString(Names(layout, s, r.events)) << ": "
                                << diff;
    }
    EXPECT_EQ(records.size(), 1u + 26u + 26u * 25u / 2u - 12u);
  }
}

// The records and the summary do not depend on the number of threads.
TEST(EventAudit, SameRecordsOnOneThreadAndOnMany) {
  std::mt19937 rng(23);
  Layout layout = testing::RandomLatticeLayout(rng, 9, 9, [](Thruster& t, auto& r) {
    t.max_thrust_N = std::uniform_int_distribution<int>(1, 3)(r);
    t.min_thrust_N = 0.0;
  });
  for (Thruster& t : layout.thrusters) {
    t.failure_modes = {{FailureMode::kOff, std::nullopt}, {FailureMode::kOn, std::nullopt}};
  }
  layout.failure_groups.push_back({"A", "pod", {0, 1, 2}, std::nullopt, true, ""});
  layout.failure_groups.push_back({"B", "pod", {3, 4}, std::nullopt, false, ""});
  const auto run = [&](int threads) {
    EventAuditOptions options;
    options.max_events = 3;
    options.sphere_radius = 0.5;
    options.threads = threads;
    std::vector<EventRecord> records;
    options.on_records = [&](const std::vector<EventRecord>& r) {
      records.insert(records.end(), r.begin(), r.end());
    };
    const EventAuditSummary s = event_audit(layout, options);
    return std::pair{s, records};
  };
  const auto [one, one_records] = run(1);
  const auto [many, many_records] = run(5);
  ASSERT_EQ(one_records.size(), many_records.size());
  for (std::size_t k = 0; k < one_records.size(); ++k) {
    ASSERT_EQ(one_records[k].events, many_records[k].events);
    EXPECT_EQ(one_records[k].inscribed_radius, many_records[k].inscribed_radius);
    EXPECT_EQ(one_records[k].ams_volume, many_records[k].ams_volume);
    EXPECT_EQ(one_records[k].covered, many_records[k].covered);
    EXPECT_EQ(one_records[k].isolated, many_records[k].isolated);
  }
  EXPECT_EQ(one.covered_by_size, many.covered_by_size);
  EXPECT_EQ(one.fault_tolerance.counterexample, many.fault_tolerance.counterexample);
  EXPECT_EQ(one.required_thrust_N, many.required_thrust_N);
}

// Parts (EventAuditOptions::task_range over event_audit_part_range) merged in order give the
// whole audit field for field, and their records in order the whole audit's records; on a layout
// with unequal thrusts (the sizing pass runs per part), stuck-on modes and groups. The tasks are
// split for balance: the parts' combination counts stay near an equal share, and the records
// stay in colexicographic order by size.
TEST(EventAudit, PartsMergeToTheWholeAudit) {
  std::mt19937 rng(29);
  Layout layout = testing::RandomLatticeLayout(rng, 9, 9, [](Thruster& t, auto& r) {
    t.max_thrust_N = std::uniform_int_distribution<int>(1, 3)(r);
    t.min_thrust_N = 0.0;
  });
  // Two-sided jets (a stuck one can be cancelled), each off or stuck on.
  for (Thruster& t : layout.thrusters) {
    t.min_thrust_N = -t.max_thrust_N;
    t.failure_modes = {{FailureMode::kOff, std::nullopt}, {FailureMode::kOn, std::nullopt}};
  }
  layout.failure_groups.push_back({"A", "pod", {0, 1, 2}, std::nullopt, true, ""});
  layout.failure_groups.push_back({"B", "pod", {3, 4}, std::nullopt, false, ""});
  EventAuditOptions options;
  options.max_events = 3;
  options.sphere_radius = 0.25;
  options.tolerate = 1;
  std::vector<EventRecord> records;
  options.on_records = [&](const std::vector<EventRecord>& r) {
    records.insert(records.end(), r.begin(), r.end());
  };
  const EventAuditSummary whole = event_audit(layout, options);
  const std::vector<EventRecord> all = records;
  ASSERT_EQ(all.size(), whole.combinations_checked);
  ASSERT_TRUE(whole.required_thrust_N);
  // Colexicographic by size: sizes increase; within a size, the events read from the largest.
  for (std::size_t k = 1; k < all.size(); ++k) {
    const std::vector<int>& a = all[k - 1].events;
    const std::vector<int>& b = all[k].events;
    ASSERT_TRUE(a.size() < b.size() ||
                (a.size() == b.size() &&
                 std::lexicographical_compare(a.rbegin(), a.rend(), b.rbegin(), b.rend())))
        << "record " << k;
  }
  const uint64_t tasks = event_audit_task_count(layout, options);
  EXPECT_GT(tasks, 1u + 20 + 19 + 18);  // more than one task per (size, largest event): split
  for (int n : {1, 2, 3, 7}) {
    SCOPED_TRACE("parts " + std::to_string(n));
    std::vector<EventAuditSummary> parts;
    records.clear();
    uint64_t expected_first = 0, largest = 0;
    for (int p = 0; p < n; ++p) {
      EventAuditOptions part = options;
      part.task_range = event_audit_part_range(layout, options, p, n);
      EXPECT_EQ(part.task_range->first, expected_first);
      expected_first = part.task_range->second;
      parts.push_back(event_audit(layout, part));
      EXPECT_TRUE(parts.back().part);
      largest = std::max(largest, parts.back().combinations_checked);
    }
    EXPECT_EQ(expected_first, tasks);
    EXPECT_LE(static_cast<double>(largest), 1.3 * whole.combinations_checked / n + 25);
    const EventAuditSummary merged = merge_event_audit_summaries(parts);
    ASSERT_EQ(records.size(), all.size());
    for (std::size_t k = 0; k < all.size(); ++k) {
      ASSERT_EQ(records[k].events, all[k].events);
      ASSERT_EQ(records[k].inscribed_radius, all[k].inscribed_radius);
      ASSERT_EQ(records[k].isolated, all[k].isolated);
    }
    EXPECT_EQ(merged.combinations_checked, whole.combinations_checked);
    EXPECT_EQ(merged.combinations_by_size, whole.combinations_by_size);
    EXPECT_EQ(merged.active_by_size, whole.active_by_size);
    EXPECT_EQ(merged.covered_by_size, whole.covered_by_size);
    EXPECT_EQ(merged.smallest_volume_by_size, whole.smallest_volume_by_size);
    ASSERT_EQ(merged.worst_by_size.size(), whole.worst_by_size.size());
    for (std::size_t k = 0; k < whole.worst_by_size.size(); ++k) {
      EXPECT_EQ(merged.worst_by_size[k].events, whole.worst_by_size[k].events);
      EXPECT_EQ(merged.worst_by_size[k].inscribed_radius, whole.worst_by_size[k].inscribed_radius);
    }
    EXPECT_EQ(merged.fault_tolerance.level, whole.fault_tolerance.level);
    EXPECT_EQ(merged.fault_tolerance.counterexample, whole.fault_tolerance.counterexample);
    EXPECT_EQ(merged.required_thrust_N, whole.required_thrust_N);
    EXPECT_EQ(merged.exact_fallbacks, whole.exact_fallbacks);
    EXPECT_FALSE(merged.part);
  }
  // A part of another audit is refused.
  EventAuditOptions other = options;
  other.max_events = 2;
  other.task_range = event_audit_part_range(layout, other, 0, 2);
  EventAuditOptions mine = options;
  mine.task_range = event_audit_part_range(layout, options, 1, 2);
  EXPECT_THROW(merge_event_audit_summaries({event_audit(layout, other), event_audit(layout, mine)}),
               InputError);
  EXPECT_THROW(event_audit_part_range(layout, options, 2, 2), InputError);
}

}  // namespace
}  // namespace thrustspace::geom
