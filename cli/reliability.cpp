#include "cli/reliability.h"

#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/atomic_file.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/present/plots.h"
#include "cli/shared_options.h"
#include "reliability/layout_reliability.h"
#include "reliability/mission_sizing.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;

struct MissionSizeOptions {
  int dimensions = 3;
  double duration_s = 0.0;
  double failure_rate_per_s = 0.0;
  double target = 0.0;
  bool json = false;
};

void RunMissionSize(const MissionSizeOptions& o) {
  const reliability::MissionSizing s =
      reliability::mission_sizing(o.dimensions, o.duration_s, o.failure_rate_per_s, o.target);
  if (o.json) {
    const json out = {{"dimensions", o.dimensions},
                      {"duration_s", o.duration_s},
                      {"failure_rate_per_s", o.failure_rate_per_s},
                      {"target_reliability", o.target},
                      {"thruster_reliability", s.thruster_reliability},
                      {"series_reliability", s.series_reliability},
                      {"required_thruster_reliability", s.required_thruster_reliability},
                      {"required_thruster_unreliability", s.required_thruster_unreliability},
                      {"sized", s.sized},
                      {"why", s.sized ? json() : json(s.why)},
                      {"thrusters_per_channel", s.sized ? json(s.thrusters_per_channel) : json()},
                      {"redundancy_level", s.sized ? json(s.redundancy_level) : json()},
                      {"n_max", s.sized ? json(s.n_max) : json()},
                      {"n_min", s.sized ? json(s.n_min) : json()}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::printf("mission sizing (paper 1, Eqs. 1-7): D = %d, %g s, failure rate %g /s, target %g\n",
              o.dimensions, o.duration_s, o.failure_rate_per_s, o.target);
  std::printf("  thruster reliability e^(-lambda t)        %.6f  (Eq. 2)\n",
              s.thruster_reliability);
  std::printf("  series reliability of %d thrusters         %.6f  (Eq. 1)\n", 2 * o.dimensions,
              s.series_reliability);
  std::printf("  required reliability per channel          %.6f  (Eq. 3; 1 - %.3g)\n",
              s.required_thruster_reliability, s.required_thruster_unreliability);
  if (!s.sized) {
    std::printf("  thrusters per channel m                   none: %s (Eq. 4)\n", s.why.c_str());
    return;
  }
  std::printf("  thrusters per channel m                   %d         (Eq. 4)\n",
              s.thrusters_per_channel);
  std::printf("  redundancy level n_r                      %d         (Eq. 5)\n",
              s.redundancy_level);
  std::printf("  n_max (one channel per thruster)          %d        (Eq. 6)\n", s.n_max);
  std::printf("  n_min (Crawford)                          %d         (Eq. 7)\n", s.n_min);
}

struct ReliabilityCommandOptions {
  LayoutOptions layout;
  bool strict = false;
  std::optional<double> duration_s;
  std::string method = "auto";
  std::string space = "torque";
  std::string curve;
  std::string plot;
  int points = 101;
  bool json = false;
};

// Returns the exit code: 1 with --strict when the mission's target reliability is not met.
int RunReliability(const ReliabilityCommandOptions& o) {
  const geom::Layout layout = o.layout.Load();
  reliability::ReliabilityOptions options;
  options.space = geom::parse_space(o.space, "--space");
  options.duration_s = o.duration_s;
  options.method = o.method == "enumeration" ? reliability::Method::kEnumeration
                   : o.method == "cut-sets"  ? reliability::Method::kCutSets
                                             : reliability::Method::kAuto;
  options.curve_points = o.points;
  std::unique_ptr<AtomicFile> curve;
  if (!o.curve.empty()) curve = std::make_unique<AtomicFile>(o.curve);
  std::unique_ptr<AtomicFile> plot;
  if (!o.plot.empty()) {
    plot = std::make_unique<AtomicFile>(o.plot);
    options.curve_points = std::max(options.curve_points, 101);
  }
  const reliability::LayoutReliability r = reliability::layout_reliability(layout, options);
  const std::optional<double>& target = layout.mission.target_reliability;
  const int verdict = o.strict && target && r.layout_reliability < *target ? 1 : 0;
  if (plot) {
    const std::string png = ReliabilityCurvePng(layout.name, r);
    plot->stream().write(png.data(), static_cast<std::streamsize>(png.size()));
    plot->Commit();
  }
  if (curve) {
    curve->stream() << "t_s,reliability\n";
    for (const auto& [t, value] : r.curve) {
      char line[64];
      std::snprintf(line, sizeof line, "%.17g,%.17g\n", t, value);
      curve->stream() << line;
    }
    curve->Commit();
  }
  if (o.json) {
    json importance = json::array();
    for (const auto& imp : r.importance) {
      importance.push_back({{"id", layout.thrusters[imp.thruster].id}, {"birnbaum", imp.birnbaum}});
    }
    json cuts = json::array();
    for (const auto& cut : r.minimal_cut_sets) cuts.push_back(Ids(layout, cut));
    json out = {{"name", layout.name},
                {"space", geom::space_name(options.space)},
                {"method", r.method},
                {"duration_s", r.duration_s},
                {"thruster_reliability", r.thruster_reliability},
                {"layout_reliability", r.layout_reliability},
                {"layout_unreliability", r.layout_unreliability},
                {"minimal_cut_sets", cuts},
                {"bdd_nodes", r.bdd_nodes},
                {"active_states_by_failures", Optional(r.active_states_by_failures)},
                {"eq20_channel_reliability", Optional(r.channel_closed_form)},
                {"mttf_s", r.mttf_s},
                {"birnbaum_importance", importance}};
    if (r.over_events) {
      json by_event = json::array();
      for (const auto& e : r.event_importance) {
        by_event.push_back({{"event", e.event}, {"birnbaum", e.birnbaum}});
      }
      out["over_events"] = true;
      out["birnbaum_importance_by_event"] = by_event;
    }
    if (r.channel_closed_form) {
      out["channels"] = r.channels;
      out["thrusters_per_channel"] = r.thrusters_per_channel;
    }
    if (layout.mission.target_reliability) {
      out["target_reliability"] = *layout.mission.target_reliability;
      out["target_met"] = r.layout_reliability >= *layout.mission.target_reliability;
    }
    std::cout << out.dump(2) << "\n";
    return verdict;
  }
  std::printf("reliability of %s over %g s (%s space, %s method)\n", layout.name.c_str(),
              r.duration_s, geom::space_name(options.space), r.method.c_str());
  bool equal = true;
  for (double x : r.thruster_reliability) equal = equal && x == r.thruster_reliability[0];
  if (equal && !r.thruster_reliability.empty()) {
    std::printf("  thruster reliability %.6f (all %d thrusters)\n", r.thruster_reliability[0],
                layout.size());
  }
  std::printf("  layout reliability   %.6f (failure probability %.6g)", r.layout_reliability,
              r.layout_unreliability);
  if (layout.mission.target_reliability) {
    std::printf("  (target %g: %s)", *layout.mission.target_reliability,
                r.layout_reliability >= *layout.mission.target_reliability ? "met" : "NOT met");
  }
  std::printf("\n");
  if (r.channel_closed_form) {
    std::printf("  paper 1 Eq. 20, (1 - F^%d)^%d: %.6f\n", r.thrusters_per_channel, r.channels,
                *r.channel_closed_form);
  }
  if (r.active_states_by_failures) {
    std::printf("  active states by failures:");
    for (uint64_t a : *r.active_states_by_failures)
      std::printf(" %llu", static_cast<unsigned long long>(a));
    std::printf("\n");
  }
  std::printf("  minimal cut sets %zu (BDD of %d nodes)\n", r.minimal_cut_sets.size(), r.bdd_nodes);
  std::printf("  mean time to failure %.6g s\n", r.mttf_s);
  std::printf("  Birnbaum importance (largest first):");
  for (std::size_t k = 0; k < r.importance.size() && k < 12; ++k) {
    std::printf(" %s:%.4g", layout.thrusters[r.importance[k].thruster].id.c_str(),
                r.importance[k].birnbaum);
  }
  std::printf("%s\n", r.importance.size() > 12 ? " ..." : "");
  if (r.over_events) {
    std::printf(
        "  over failure events: one variable per event (thruster modes as competing risks, a "
        "stuck-on jet isolated by its valve, groups independent)\n");
    std::printf("  Birnbaum importance by event (largest first):");
    for (std::size_t k = 0; k < r.event_importance.size() && k < 12; ++k) {
      std::printf(" %s:%.4g", r.event_importance[k].event.c_str(), r.event_importance[k].birnbaum);
    }
    std::printf("%s\n", r.event_importance.size() > 12 ? " ..." : "");
  }
  return verdict;
}

}  // namespace

void AddMissionSizeCommand(CLI::App& app) {
  auto o = std::make_shared<MissionSizeOptions>();
  CLI::App* command = app.add_subcommand(
      "mission-size", "paper 1 Eqs. 1-7: thrusters per channel, redundancy level, n_max, n_min");
  command->add_option("--dimensions", o->dimensions, "controlled dimensions D (3 for attitude)")
      ->required();
  command->add_option("--duration", o->duration_s, "mission duration [s]")->required();
  command->add_option("--failure-rate", o->failure_rate_per_s, "thruster failure rate [1/s]")
      ->required();
  command->add_option("--target", o->target, "desired reliability of the thrusters")->required();
  AddJsonFlag(command, o->json);
  command->callback([o] { RunMissionSize(*o); });
}

void AddReliabilityCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ReliabilityCommandOptions>();
  CLI::App* command =
      app.add_subcommand("reliability",
                         "layout reliability (active-state enumeration or cut sets + BDD), R(t), "
                         "MTTF, Birnbaum importance");
  o->layout.AddTo(*command);
  command->add_option("--duration", o->duration_s,
                      "mission duration [s] (default mission.duration_s)");
  command->add_option("--method", o->method, "auto, enumeration or cut-sets (default auto)")
      ->check(CLI::IsMember({"auto", "enumeration", "cut-sets"}));
  AddSpaceOption(command, o->space);
  command->add_option("--curve", o->curve, "write R(t) on [0, duration] as CSV to this file");
  command->add_option("--plot", o->plot, "write R(t) as a PNG plot to this file");
  command->add_option("--points", o->points, "samples of R(t) (default 101)")
      ->check(CLI::Range(2, 1000000));
  AddJsonFlag(command, o->json);
  AddStrictFlag(command, o->strict, "the mission's target reliability is not met");
  command->callback([o, &exit_code] { exit_code = RunReliability(*o); });
}

}  // namespace thrustspace::cli
