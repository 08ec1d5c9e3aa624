#include "reliability/layout_reliability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "geom/audit.h"
#include "geom/failure_events.h"
#include "geom/input_error.h"
#include "geom/redundancy.h"
#include "reliability/cut_set_bdd.h"

namespace thrustspace::reliability {
namespace {

std::vector<double> FailureRates(const geom::Layout& layout) {
  std::vector<double> rates;
  for (int i = 0; i < layout.size(); ++i) {
    const auto& rate = layout.thrusters[i].failure_rate_per_s;
    if (!rate) {
      throw geom::InputError(layout.source,
                             "thrusters[" + std::to_string(i) + "].failure_rate_per_s",
                             "a failure rate [1/s] (or defaults.failure_rate_per_s)", "nothing");
    }
    rates.push_back(*rate);
  }
  return rates;
}

std::vector<double> FailureProbabilities(const std::vector<double>& rates, double t) {
  std::vector<double> q(rates.size());
  for (std::size_t i = 0; i < rates.size(); ++i) q[i] = -std::expm1(-rates[i] * t);
  return q;
}

// Sum over active states of their probability; the states come from the audit's fast path
// (hyperplane counts), independent of the cut sets.
double ByEnumeration(const geom::Layout& layout, geom::Space space, const std::vector<double>& q,
                     std::vector<uint64_t>& active_by_failures) {
  const int n = layout.size();
  active_by_failures.assign(n + 1, 0);
  double reliability = 0.0;
  geom::AuditOptions options;
  options.space = space;
  options.on_records = [&](const std::vector<geom::SubsetRecord>& records) {
    for (const geom::SubsetRecord& r : records) {
      if (!r.active) continue;
      ++active_by_failures[r.failures];
      double p = 1.0;
      for (int i = 0; i < n; ++i) p *= ((r.failed >> i) & 1) ? q[i] : 1.0 - q[i];
      reliability += p;
    }
  };
  geom::audit(layout, options);
  return reliability;
}

// Eq. 20 applies when the minimal cut sets are disjoint channels of equal size whose thrusters
// have identical columns and one failure rate, covering every thruster.
void ChannelForm(const geom::Layout& layout, const std::vector<std::vector<int>>& cuts,
                 const std::vector<double>& rates, double duration_s, LayoutReliability& out) {
  if (cuts.empty() || cuts[0].empty()) return;
  const std::size_t m = cuts[0].size();
  std::vector<int> seen(layout.size(), 0);
  const Eigen::MatrixXd b = geom::effectiveness_matrix(layout, geom::Space::kTorque);
  for (const auto& cut : cuts) {
    if (cut.size() != m) return;
    for (int i : cut) {
      if (seen[i]++ || rates[i] != rates[0] || b.col(i) != b.col(cut[0])) return;
    }
  }
  if (std::find(seen.begin(), seen.end(), 0) != seen.end()) return;
  const double f = -std::expm1(-rates[0] * duration_s);
  out.channels = static_cast<int>(cuts.size());
  out.thrusters_per_channel = static_cast<int>(m);
  out.channel_closed_form = std::pow(1.0 - std::pow(f, static_cast<double>(m)), out.channels);
}

// MTTF = integral of R(t) on [0, inf), with t = tau s / (1 - s) on s in [0, 1) and composite
// 8-point Gauss-Legendre on 24 panels: R falls off like a sum of exponentials, so the integrand is
// smooth and vanishes at s = 1.
double MeanTimeToFailure(const std::function<double(double)>& reliability_at, double tau) {
  static const double kNodes[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                   0.9602898564975363};
  static const double kWeights[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                     0.1012285362903763};
  const int panels = 24;
  double sum = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double a = static_cast<double>(p) / panels, b = static_cast<double>(p + 1) / panels;
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    for (int k = 0; k < 4; ++k) {
      for (int sign : {-1, 1}) {
        const double s = mid + sign * half * kNodes[k];
        const double t = tau * s / (1.0 - s);
        sum += half * kWeights[k] * reliability_at(t) * tau / ((1.0 - s) * (1.0 - s));
      }
    }
  }
  return sum;
}

std::string BracketText(std::pair<double, double> bracket) {
  // 3 significant digits move a value by at most 0.5 %, inside the 1 % outward margin.
  char text[200];
  std::snprintf(text, sizeof text,
                "proven without the diagram: the layout unreliability lies in [%.3g, %.3g] (its "
                "most probable cut set; the union bound over all of them)",
                bracket.first, bracket.second);
  return text;
}

// The failure events as BDD variables: one per event, with the probability that makes independent
// variables exact. A thruster's modes are competing risks (rates lambda_m, Lambda their sum): it
// has failed by t in mode m with p_m = lambda_m / Lambda (1 - e^(-Lambda t)), and in no other.
// Its stuck-on jet is isolated by its valve (its group's members go off), which takes the jet off
// as well, so the "off and on" corner of two independent variables has the effect of "on": with
// q_on = p_on and q_off = p_off / (1 - p_on), the independent model gives each effect its exact
// probability. A degraded jet keeps activity (its bounds shrink, its direction stays): its
// variable enters no cut set.
struct EventModel {
  std::vector<geom::FailureEvent> events;
  std::vector<std::vector<int>> takes_out;  // per thruster: the variables that take it off
  std::vector<double> rate;                 // per event [1/s]
  std::vector<int> thruster_of;             // per event: its thruster, -1 for a group
  double rate_sum = 0.0;

  // q per variable at time t.
  std::vector<double> Probabilities(const geom::Layout& layout, double t) const {
    std::vector<double> q(events.size(), 0.0);
    std::vector<double> total(layout.size(), 0.0);
    for (std::size_t e = 0; e < events.size(); ++e) {
      if (thruster_of[e] >= 0) total[thruster_of[e]] += rate[e];
    }
    std::vector<double> p_on(layout.size(), 0.0);
    const auto share = [&](std::size_t e) {
      const double lambda = total[thruster_of[e]];
      return lambda > 0.0 ? rate[e] / lambda * -std::expm1(-lambda * t) : 0.0;
    };
    for (std::size_t e = 0; e < events.size(); ++e) {
      if (thruster_of[e] >= 0 && events[e].mode == geom::FailureMode::kOn) {
        p_on[thruster_of[e]] = q[e] = share(e);
      }
    }
    for (std::size_t e = 0; e < events.size(); ++e) {
      if (thruster_of[e] < 0) {
        q[e] = -std::expm1(-rate[e] * t);
      } else if (events[e].mode == geom::FailureMode::kOff) {
        q[e] = share(e) / (1.0 - p_on[thruster_of[e]]);
      } else if (events[e].mode == geom::FailureMode::kDegraded) {
        q[e] = share(e);
      }
    }
    return q;
  }
};

EventModel BuildEventModel(const geom::Layout& layout) {
  EventModel m;
  m.events = geom::layout_failure_events(layout);
  m.takes_out.assign(layout.size(), {});
  std::vector<int> off_var(layout.size(), -1), on_var(layout.size(), -1);
  std::vector<int> group_var(layout.failure_groups.size(), -1);
  for (std::size_t e = 0; e < m.events.size(); ++e) {
    const geom::FailureEvent& ev = m.events[e];
    if (ev.kind == geom::FailureEvent::Kind::kGroup) {
      group_var[ev.index] = static_cast<int>(e);
      const geom::FailureGroup& g = layout.failure_groups[ev.index];
      if (!g.failure_rate_per_s) {
        throw geom::InputError(
            layout.source, "failure_groups[" + std::to_string(ev.index) + "].failure_rate_per_s",
            "the group's failure rate [1/s] for a reliability over events", "nothing");
      }
      m.rate.push_back(*g.failure_rate_per_s);
      m.thruster_of.push_back(-1);
      continue;
    }
    const int i = ev.index;
    const geom::Thruster& t = layout.thrusters[i];
    const std::vector<geom::ThrusterFailureMode> modes = layout.failure_modes_of(i);
    std::size_t k = 0;
    while (modes[k].mode != ev.mode) ++k;
    std::optional<double> rate = modes[k].failure_rate_per_s;
    if (!rate && ev.mode == geom::FailureMode::kOff) rate = t.failure_rate_per_s;
    if (!rate) {
      const std::string field = t.failure_modes.empty()
                                    ? "thrusters[" + std::to_string(i) + "].failure_rate_per_s"
                                    : "thrusters[" + std::to_string(i) + "].failure_modes[" +
                                          std::to_string(k) + "].failure_rate_per_s";
      throw geom::InputError(layout.source, field,
                             "a failure rate [1/s] for the \"" +
                                 std::string(geom::failure_mode_name(ev.mode)) + "\" mode",
                             "nothing");
    }
    if (ev.mode == geom::FailureMode::kOn && geom::isolating_group(layout, i) < 0) {
      throw geom::InputError(
          layout.source,
          "thrusters[" + std::to_string(i) + "].failure_modes[" + std::to_string(k) + "]",
          "a stuck-on mode only on a thruster in an isolating group (failure_groups[].isolates) "
          "for a reliability over events: a stuck jet nobody isolates leaves a shifted set, which "
          "no cut set describes",
          "\"on\" on \"" + t.id + "\" without a valve");
    }
    m.rate.push_back(*rate);
    m.thruster_of.push_back(i);
    if (ev.mode == geom::FailureMode::kOff) off_var[i] = static_cast<int>(e);
    if (ev.mode == geom::FailureMode::kOn) on_var[i] = static_cast<int>(e);
  }
  for (double r : m.rate) m.rate_sum += r;
  for (int i = 0; i < layout.size(); ++i) {
    std::vector<int>& out = m.takes_out[i];
    if (off_var[i] >= 0) out.push_back(off_var[i]);
    for (std::size_t g = 0; g < layout.failure_groups.size(); ++g) {
      const std::vector<int>& members = layout.failure_groups[g].thrusters;
      if (!std::binary_search(members.begin(), members.end(), i)) continue;
      out.push_back(group_var[g]);
      if (!layout.failure_groups[g].isolates) continue;
      for (int j : members) {
        if (on_var[j] >= 0) out.push_back(on_var[j]);  // the valve closed on a stuck member
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  return m;
}

// layout_reliability over failure events (see EventModel).
void OverEvents(const geom::Layout& layout, const ReliabilityOptions& options,
                LayoutReliability& out) {
  if (options.method == Method::kEnumeration) {
    throw geom::InputError("ReliabilityOptions::method", "",
                           "cut-sets for a layout with failure events (failure groups, stuck-on "
                           "or degraded modes)",
                           "enumeration");
  }
  const EventModel m = BuildEventModel(layout);
  out.method = "cut-sets over events";
  out.over_events = true;
  for (int i = 0; i < layout.size(); ++i) {
    double lambda = 0.0;
    for (std::size_t e = 0; e < m.events.size(); ++e) {
      if (m.thruster_of[e] == i) lambda += m.rate[e];
    }
    out.thruster_reliability.push_back(std::exp(-lambda * out.duration_s));
  }
  out.minimal_cut_sets = geom::redundancy(layout, options.space).minimal_cut_sets;
  const int variables = static_cast<int>(m.events.size());
  std::unique_ptr<CutSetBdd> built;
  try {
    built = std::make_unique<CutSetBdd>(variables, out.minimal_cut_sets, m.takes_out);
  } catch (const BddTooLarge& error) {
    throw geom::InputError(layout.source, "",
                           "a layout whose event failure function has a BDD of at most " +
                               std::to_string(kMaxBddNodes) + " nodes",
                           std::string(error.what()));
  }
  const CutSetBdd& bdd = *built;
  out.bdd_nodes = bdd.nodes();
  const auto reliability_at = [&](double t) {
    return 1.0 - bdd.failure_probability(m.Probabilities(layout, t));
  };
  const std::vector<double> q = m.Probabilities(layout, out.duration_s);
  out.event_probability = q;
  out.layout_unreliability = bdd.failure_probability(q);
  out.layout_reliability = 1.0 - out.layout_unreliability;
  const double tau = m.rate_sum > 0.0 ? variables / m.rate_sum : out.duration_s;
  out.mttf_s = m.rate_sum > 0.0 ? MeanTimeToFailure(reliability_at, tau) : HUGE_VAL;
  const std::vector<double> gradient = bdd.failure_gradient(q);
  for (std::size_t e = 0; e < m.events.size(); ++e) {
    out.event_importance.push_back({geom::event_name(layout, m.events[e]), gradient[e]});
    if (m.thruster_of[e] >= 0 && m.events[e].mode == geom::FailureMode::kOff) {
      out.importance.push_back({m.thruster_of[e], gradient[e]});
    }
  }
  const auto larger = [](double a, double b) {
    return a > b + 1e-12 * std::max(std::abs(a), std::abs(b));
  };
  std::stable_sort(out.event_importance.begin(), out.event_importance.end(),
                   [&](const EventImportance& a, const EventImportance& b) {
                     return larger(a.birnbaum, b.birnbaum);
                   });
  std::stable_sort(out.importance.begin(), out.importance.end(),
                   [&](const ThrusterImportance& a, const ThrusterImportance& b) {
                     return larger(a.birnbaum, b.birnbaum);
                   });
  for (int k = 0; k < options.curve_points; ++k) {
    const double t = options.curve_points == 1 ? out.duration_s
                                               : out.duration_s * k / (options.curve_points - 1);
    out.curve.emplace_back(t, reliability_at(t));
  }
}

}  // namespace

std::pair<double, double> unreliability_bracket(const std::vector<std::vector<int>>& cut_sets,
                                                const std::vector<double>& q) {
  // Long double products: no underflow above ~1e-4900; a term below that is covered by adding
  // the smallest long double to each.
  long double lower = 0.0L, upper = 0.0L;
  for (const std::vector<int>& cut : cut_sets) {
    long double product = 1.0L;
    for (int i : cut) product *= q.at(i);
    lower = std::max(lower, product);
    upper += product + std::numeric_limits<long double>::denorm_min();
  }
  // To double: round the lower bound down and the upper bound up, beside the 1 % margins.
  const double low = std::nextafter(static_cast<double>(lower * 0.99L), 0.0);
  const double high = std::min(1.0, std::nextafter(static_cast<double>(upper * 1.01L), 2.0) +
                                        std::numeric_limits<double>::denorm_min());
  return {std::max(0.0, low), high};
}

LayoutReliability layout_reliability(const geom::Layout& layout,
                                     const ReliabilityOptions& options) {
  LayoutReliability out;
  const std::optional<double> duration =
      options.duration_s ? options.duration_s : layout.mission.duration_s;
  if (!duration) {
    throw geom::InputError(layout.source, "mission.duration_s",
                           "a mission duration [s] (or ReliabilityOptions::duration_s)", "nothing");
  }
  if (!std::isfinite(*duration) || !(*duration > 0.0)) {
    throw geom::InputError("ReliabilityOptions::duration_s", "", "a duration > 0 [s]",
                           std::to_string(*duration));
  }
  out.duration_s = *duration;
  const int n = layout.size();
  if (layout.has_failure_events()) {
    OverEvents(layout, options, out);
    return out;
  }
  if (options.method == Method::kEnumeration && n > kMaxEnumerationThrusters) {
    throw geom::InputError("ReliabilityOptions::method", "",
                           "cut-sets for more than " + std::to_string(kMaxEnumerationThrusters) +
                               " thrusters (2^n states)",
                           "enumeration with " + std::to_string(n) + " thrusters");
  }
  const std::vector<double> rates = FailureRates(layout);
  const std::vector<double> q = FailureProbabilities(rates, out.duration_s);
  for (double qi : q) out.thruster_reliability.push_back(1.0 - qi);

  out.minimal_cut_sets = geom::redundancy(layout, options.space).minimal_cut_sets;
  std::unique_ptr<CutSetBdd> built;
  try {
    built = std::make_unique<CutSetBdd>(n, out.minimal_cut_sets);
  } catch (const BddTooLarge& error) {
    throw geom::InputError(layout.source, "",
                           "a layout whose cut-set function has a BDD of at most " +
                               std::to_string(kMaxBddNodes) + " nodes",
                           std::to_string(out.minimal_cut_sets.size()) +
                               " minimal cut sets: " + error.what() + "; " +
                               BracketText(unreliability_bracket(out.minimal_cut_sets, q)));
  }
  const CutSetBdd& bdd = *built;
  out.bdd_nodes = bdd.nodes();
  const auto reliability_at = [&](double t) {
    return 1.0 - bdd.failure_probability(FailureProbabilities(rates, t));
  };

  const bool enumerate = options.method == Method::kEnumeration ||
                         (options.method == Method::kAuto && n <= kAutoEnumerationThrusters);
  if (enumerate) {
    out.method = "enumeration";
    std::vector<uint64_t> active;
    out.layout_reliability = ByEnumeration(layout, options.space, q, active);
    out.active_states_by_failures = active;
  } else {
    out.method = "cut-sets";
    out.layout_reliability = 1.0 - bdd.failure_probability(q);
  }
  out.layout_unreliability = bdd.failure_probability(q);
  if (options.space == geom::Space::kTorque) {
    ChannelForm(layout, out.minimal_cut_sets, rates, out.duration_s, out);
  }

  double rate_sum = 0.0;
  for (double r : rates) rate_sum += r;
  const double tau = rate_sum > 0.0 ? n / rate_sum : out.duration_s;
  out.mttf_s = rate_sum > 0.0 ? MeanTimeToFailure(reliability_at, tau) : HUGE_VAL;

  const std::vector<double> gradient = bdd.failure_gradient(q);
  for (int i = 0; i < n; ++i) out.importance.push_back({i, gradient[i]});
  // Largest first; values equal to rounding (symmetric thrusters) keep thruster order.
  std::stable_sort(out.importance.begin(), out.importance.end(),
                   [](const ThrusterImportance& a, const ThrusterImportance& b) {
                     const double tie =
                         1e-12 * std::max(std::abs(a.birnbaum), std::abs(b.birnbaum));
                     return a.birnbaum > b.birnbaum + tie;
                   });
  for (int k = 0; k < options.curve_points; ++k) {
    const double t = options.curve_points == 1 ? out.duration_s
                                               : out.duration_s * k / (options.curve_points - 1);
    out.curve.emplace_back(t, reliability_at(t));
  }
  return out;
}

}  // namespace thrustspace::reliability
