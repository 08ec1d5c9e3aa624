#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/layout.h"

namespace thrustspace::reliability {

enum class Method { kAuto, kEnumeration, kCutSets };

inline constexpr int kMaxEnumerationThrusters = 24;   // 2^n states
inline constexpr int kAutoEnumerationThrusters = 16;  // kAuto enumerates up to here

struct ReliabilityOptions {
  geom::Space space = geom::Space::kTorque;
  std::optional<double> duration_s;  // [s] default: mission.duration_s
  Method method = Method::kAuto;
  int curve_points = 101;  // R(t) samples on [0, duration]; 0 for none
};

struct EventImportance {
  std::string event;      // geom::event_name
  double birnbaum = 0.0;  // dP(system failed)/dq of the event's variable
};

struct ThrusterImportance {
  int thruster = 0;
  double birnbaum = 0.0;  // R(system | thruster works) - R(system | thruster failed)
};

// The probability that the set of thrusters failed at the end of the mission is an active state
// (the remaining columns positively span the space), with exponential lives at each thruster's own
// failure_rate_per_s.
struct LayoutReliability {
  std::string method;  // "enumeration" or "cut-sets"
  double duration_s = 0.0;
  std::vector<double> thruster_reliability;  // e^(-lambda_i t), per thruster
  double layout_reliability = 0.0;
  double layout_unreliability = 0.0;  // 1 - R from the cut sets, with all its digits near R = 1
  std::vector<std::vector<int>> minimal_cut_sets;
  int bdd_nodes = 0;
  // Enumeration: active states by number of failed thrusters (paper 1, Table 9 / Eqs. 23-24).
  std::optional<std::vector<uint64_t>> active_states_by_failures;
  // Paper 1 Eq. 20, (1 - F^m)^c, when the layout is c disjoint channels of m identical thrusters
  // at one failure rate (configuration 1); empty otherwise.
  std::optional<double> channel_closed_form;
  int channels = 0;
  int thrusters_per_channel = 0;
  double mttf_s = 0.0;                         // integral of R(t) over [0, inf)
  std::vector<ThrusterImportance> importance;  // Birnbaum, largest first
  // Over failure events (a layout with failure groups or stuck-on/degraded modes): one BDD
  // variable per event; `importance` is then each thruster's off event.
  bool over_events = false;
  std::vector<EventImportance> event_importance;  // Birnbaum, largest first
  std::vector<double> event_probability;          // q of each event's variable at the end
  std::vector<std::pair<double, double>> curve;   // (t [s], R(t)) on [0, duration]
};

// Throws geom::InputError when a thruster has no failure rate (naming the field to add), no
// duration is known (--duration or mission.duration_s), or --method enumeration is asked for more
// than kMaxEnumerationThrusters thrusters.
LayoutReliability layout_reliability(const geom::Layout& layout, const ReliabilityOptions& options);

// A proven bracket on P(some minimal cut set has failed entirely) that needs no diagram: the most
// probable cut set's probability below, the union bound (sum over cut sets, capped at 1) above,
// for independent failure probabilities q indexed by thruster. Each bound is rounded outward by
// 1 % so that it holds despite the rounding of the products. Used in the refusal of a layout whose
// diagram is too large.
std::pair<double, double> unreliability_bracket(const std::vector<std::vector<int>>& cut_sets,
                                                const std::vector<double>& q);

}  // namespace thrustspace::reliability
