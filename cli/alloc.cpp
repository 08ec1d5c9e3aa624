#include "cli/alloc.h"

#include <cmath>
#include <cstdio>
#include <future>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "alloc/allocator.h"
#include "alloc/attainable.h"
#include "cli/atomic_file.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/present/allocators.h"
#include "cli/present/plots.h"
#include "cli/present/pure.h"
#include "cli/progress.h"
#include "cli/shared_options.h"
#include "geom/audit.h"
#include "geom/failure_events.h"
#include "geom/input_error.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;

Eigen::VectorXd ParseVector(const std::string& text, int size, const std::string& flag) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || end == part.c_str() || *end != '\0' || !std::isfinite(v)) {
      throw geom::InputError(flag, "", std::to_string(size) + " comma-separated finite numbers",
                             "\"" + text + "\"");
    }
    values.push_back(v);
  }
  if (static_cast<int>(values.size()) != size) {
    throw geom::InputError(flag, "", std::to_string(size) + " comma-separated numbers",
                           "\"" + text + "\"");
  }
  return Eigen::Map<Eigen::VectorXd>(values.data(), size);
}

struct AllocOptions {
  LayoutOptions layout;
  std::string allocator = "lp";
  std::string torque, force, wrench;
  std::string fail;
  std::string cost;
  bool json = false;
};

void RunAlloc(const AllocOptions& o) {
  const int given = !o.torque.empty() + !o.force.empty() + !o.wrench.empty();
  if (given != 1) {
    throw CLI::ValidationError("--torque/--force/--wrench", "give exactly one desired vector");
  }
  const geom::Layout loaded = o.layout.Load();
  const geom::Space space = !o.torque.empty()  ? geom::Space::kTorque
                            : !o.force.empty() ? geom::Space::kForce
                                               : geom::Space::kWrench;
  const Eigen::VectorXd desired =
      space == geom::Space::kTorque  ? ParseVector(o.torque, 3, "--torque")
      : space == geom::Space::kForce ? ParseVector(o.force, 3, "--force")
                                     : ParseVector(o.wrench, 6, "--wrench");
  // --fail takes every failure event: a degraded thruster's bounds shrink; a stuck-on one is
  // out of the allocation, its column x max thrust taken from the demand first.
  const std::vector<geom::FailureEvent> events =
      geom::parse_failure_events(loaded, o.fail, "--fail");
  const geom::FailureEffect effect = geom::failure_effect(loaded, events);
  const geom::Layout layout = geom::degraded_layout(loaded, effect.degraded);
  std::vector<int> failed = effect.failed;
  failed.insert(failed.end(), effect.stuck_on.begin(), effect.stuck_on.end());
  const alloc::AllocationProblem problem = alloc::allocation_problem(layout, space, failed);
  alloc::AllocatorOptions options;
  if (!o.cost.empty()) options.lp_cost = ParseVector(o.cost, layout.size(), "--cost");
  const std::unique_ptr<alloc::Allocator> allocator = alloc::with_stuck_on(
      alloc::make_allocator(o.allocator, problem, options), problem, effect.stuck_on);
  const alloc::Allocation a = allocator->allocate(desired);
  const char* key = space == geom::Space::kTorque  ? "achieved_torque_Nm"
                    : space == geom::Space::kForce ? "achieved_force_N"
                                                   : "achieved_wrench";
  if (o.json) {
    const json out = {{"name", layout.name},
                      {"allocator", allocator->name()},
                      {"space", geom::space_name(space)},
                      {"failed", Ids(layout, effect.failed)},
                      {"stuck_on", Ids(layout, effect.stuck_on)},
                      {"degraded", Ids(layout, effect.degraded)},
                      {"events", geom::event_names(layout, events)},
                      {"ids", layout.ids()},
                      {"desired", Vector(desired)},
                      {"thrust_N", Vector(a.thrust_N)},
                      {key, Vector(a.achieved)},
                      {"residual", Vector(a.residual)},
                      {"status", alloc::status_name(a.status)},
                      {"why", a.why}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::printf("%s allocation on %s (%s space): %s%s%s\n", allocator->name(), layout.name.c_str(),
              geom::space_name(space), alloc::status_name(a.status), a.why.empty() ? "" : " - ",
              a.why.c_str());
  std::printf("  thrust [N]:");
  for (int i = 0; i < layout.size(); ++i) {
    std::printf(" %s:%.6g", layout.thrusters[i].id.c_str(), a.thrust_N[i]);
  }
  std::printf("\n  achieved:");
  for (int k = 0; k < a.achieved.size(); ++k) std::printf(" %.9g", a.achieved[k]);
  std::printf("  (residual %.3g)\n", a.residual.norm());
}

struct CompareOptions {
  LayoutOptions layout;
  std::string fail;
  std::string space = "torque";
  std::optional<int> max_failures;
  std::optional<int> tolerate;
  std::optional<double> sphere;
  int samples = kDefaultSamples;
  // Per failure subset of the sweep: rpi's required-thrust bracket needs its radius only.
  int sweep_samples = 40;
  std::string plot;
  bool json = false;
  std::optional<std::string> pure;
  bool other_given = false;  // --space, --max-failures, --tolerate or --plot (not with --pure)
};

// compare --pure: the allocators with 6-D demands (0, x) against the exact pure set.
void RunComparePure(const CompareOptions& o, const geom::Layout& layout,
                    const std::vector<int>& failed, const std::vector<int>& stuck_on) {
  if (o.other_given) {
    throw geom::InputError("--pure", "",
                           "no --space, --max-failures, --tolerate or --plot beside it (audit "
                           "--pure sweeps failures)",
                           "one of them");
  }
  geom::PureSetOptions options;
  options.kind = geom::parse_pure_kind(*o.pure, "--pure");
  options.failed = failed;
  options.stuck_on = stuck_on;
  const RequiredSphere sphere = ResolvePureSphere(o.sphere, layout, options.kind);
  options.sphere_radius = sphere.radius;
  const alloc::PureComparison c = alloc::compare_pure(layout, options);
  const double whole = c.set.status == geom::PureStatus::kFull ? c.set.volume : 0.0;
  json rows = json::array();
  for (const alloc::PureComparisonRow& row : c.rows) {
    json item = {{"name", row.name},
                 {"method", row.reach || row.rpi ? json(row.method) : json(nullptr)}};
    if (row.rpi) {
      const alloc::AllocatorReach& r = *row.rpi;
      AddReachJson(item, r, "volume", whole > 0.0);
      item["pieces"] = r.pieces;
      if (sphere.radius) {
        item["sphere_covered"] =
            *sphere.radius <= r.inscribed_radius
                ? json(true)
                : (*sphere.radius > r.inscribed_radius_upper ? json(false) : json(nullptr));
      }
    } else if (row.reach) {
      item["status"] = geom::pure_status_name(row.reach->status);
      item["volume"] = row.reach->volume;
      item["volume_ratio"] = whole > 0.0 ? json(row.reach->volume / whole) : json(nullptr);
      item["inscribed_radius"] = row.reach->inscribed_radius;
      item["sphere_covered"] = Optional(row.reach->sphere_covered);
    } else {
      item["note"] = row.skipped;
    }
    rows.push_back(item);
  }
  const json out = {{"name", layout.name},
                    {"pure", geom::pure_kind_name(options.kind)},
                    {"failed", Ids(layout, c.set.failed)},
                    {"stuck_on", Ids(layout, c.set.stuck_on)},
                    {"pure_set", PureSetJson(layout, c.set, sphere.source, false)},
                    {"allocators", rows}};
  if (o.json) {
    std::cout << out.dump(2) << "\n";
    return;
  }
  const char* unit = PureUnit(options.kind);
  std::printf(
      "allocators on %s, %s with 6-D demands (failed: %s%s): %s\n", layout.name.c_str(),
      PureTitle(options.kind).c_str(), IdList(layout, c.set.failed).c_str(),
      c.set.stuck_on.empty() ? "" : ("; stuck on: " + IdList(layout, c.set.stuck_on)).c_str(),
      PureSummary(c.set).c_str());
  std::printf("  %-7s %14s %8s %12s  %s\n", "name", "volume", "ratio", "radius", "method");
  for (const alloc::PureComparisonRow& row : c.rows) {
    if (row.rpi) {
      const alloc::AllocatorReach& r = *row.rpi;
      if (r.exact()) {
        char ratio[32] = "-";
        if (whole > 0.0) std::snprintf(ratio, sizeof ratio, "%.4f", r.volume_ratio);
        std::printf("  %-7s %14.6g %8s %12.6g  exact (%d saturation patterns)", row.name.c_str(),
                    r.volume, ratio, r.inscribed_radius, r.pieces);
      } else {
        std::printf(
            "  %-7s %14s %8s %12s  bracket: volume [%.6g, %.6g], ratio [%.4f, %.4f], radius "
            "[%.6g, %.6g] (%d saturation patterns)",
            row.name.c_str(), "-", "-", "-", r.volume, r.volume_upper, r.volume_ratio,
            r.volume_ratio_upper, r.inscribed_radius, r.inscribed_radius_upper, r.pieces);
      }
      if (sphere.radius) {
        const char* verdict = *sphere.radius <= r.inscribed_radius        ? "covered"
                              : *sphere.radius > r.inscribed_radius_upper ? "NOT covered"
                                                                          : "not decided";
        std::printf("; sphere %g %s %s", *sphere.radius, unit, verdict);
      }
      std::printf("\n");
      continue;
    }
    if (!row.reach) {
      std::printf("  %-7s  %s\n", row.name.c_str(), row.skipped.c_str());
      continue;
    }
    const geom::PureSet& r = *row.reach;
    char ratio[32] = "-";
    if (whole > 0.0) std::snprintf(ratio, sizeof ratio, "%.4f", r.volume / whole);
    std::printf("  %-7s %14.6g %8s %12.6g  %s", row.name.c_str(), r.volume, ratio,
                r.inscribed_radius, row.method.c_str());
    if (r.status != geom::PureStatus::kFull) {
      std::printf(" (%s)",
                  r.status == geom::PureStatus::kEmpty ? "reaches nothing" : "flat: no interior");
    }
    if (r.sphere_covered) {
      std::printf("; sphere %g %s %s", *r.sphere_radius, unit,
                  *r.sphere_covered ? "covered" : "NOT covered");
    }
    std::printf("\n");
  }
}

// The comparison as text: the table of allocators, each with its required thrust after any
// `tolerate` failures when a sphere is set.
void PrintComparison(const geom::Layout& layout, geom::Space space, const std::vector<int>& failed,
                     const std::vector<int>& stuck_on, const alloc::AllocatorComparison& comparison,
                     const alloc::FailureSweep& swept, std::optional<double> sphere, int tolerate,
                     const json& out) {
  const geom::AttainableSet& ams = comparison.ams;
  const std::vector<alloc::AllocatorComparisonRow>& nominal = comparison.rows;
  std::printf("allocators on %s (%s space; failed: %s%s): AMS volume %.6g, inscribed radius %.6g\n",
              layout.name.c_str(), geom::space_name(space), IdList(layout, failed).c_str(),
              stuck_on.empty() ? "" : ("; stuck on: " + IdList(layout, stuck_on)).c_str(),
              ams.volume, ams.inscribed_radius);
  std::printf("  %-7s %14s %8s %12s  %s\n", "name", "volume", "ratio", "radius", "method");
  for (const alloc::AllocatorComparisonRow& row : nominal) {
    if (!row.reach) {
      std::printf("  %-7s  not applicable: %s\n", row.name.c_str(), row.skipped.c_str());
      continue;
    }
    const alloc::AllocatorReach& r = *row.reach;
    if (r.exact()) {
      std::printf("  %-7s %14.6g %8.4f %12.6g  %s", row.name.c_str(), r.volume, r.volume_ratio,
                  r.inscribed_radius, r.method.c_str());
    } else {
      std::printf(
          "  %-7s %14s %8s %12s  bracket: volume [%.6g, %.6g], ratio [%.4f, %.4f], "
          "radius [%.6g, %.6g]",
          row.name.c_str(), "-", "-", "-", r.volume, r.volume_upper, r.volume_ratio,
          r.volume_ratio_upper, r.inscribed_radius, r.inscribed_radius_upper);
    }
    if (r.pieces > 0) std::printf(" (%d saturation patterns)", r.pieces);
    if (r.covering_exact) {
      std::printf("; covering radius of the %g sphere %.6g (exact: Delaunay of its commands)",
                  *sphere, r.covering_radius);
    } else if (r.covering_radius >= 0.0) {
      std::printf("; covering radius of the %g sphere [%.6g, %.6g] (%d demands on it)", *sphere,
                  r.covering_radius, r.covering_radius_upper, r.samples);
    }
    if (!row.skipped.empty()) std::printf(" (%s)", row.skipped.c_str());
    if (sphere && swept.smallest_radius.count(row.name)) {
      const alloc::Bracket& radius = swept.smallest_radius.at(row.name);
      const alloc::Bracket thrust = alloc::required_thrust(*sphere, radius);
      if (radius.exact() && radius.lower > 0.0) {
        std::printf("; %.6g N for %g after any %d failures", thrust.upper, *sphere, tolerate);
      } else if (radius.exact()) {
        std::printf("; no thrust suffices after %d failures", tolerate);
      } else if (radius.lower > 0.0) {
        std::printf("; [%.6g, %.6g] N for %g after any %d failures", thrust.lower, thrust.upper,
                    *sphere, tolerate);
      } else {
        std::printf("; at least %.6g N for %g after any %d failures (no ball proven)", thrust.lower,
                    *sphere, tolerate);
      }
    }
    std::printf("\n");
  }
  if (out.contains("sweep_skipped")) {
    std::printf("  failure sweep not run: %s\n", out["sweep_skipped"].get<std::string>().c_str());
  }
}

void RunCompare(const CompareOptions& o) {
  // Degraded thrusters are the layout's bounds scaled: every allocator sees them.
  const SelectedFailures selected = SelectFailures(o.layout.Load(), o.fail);
  const geom::Layout& layout = selected.layout;
  if (o.pure) {
    RunComparePure(o, layout, selected.failed, selected.stuck_on);
    return;
  }
  const geom::Space space = geom::parse_space(o.space, "--space");
  const std::vector<int>& failed = selected.failed;
  std::unique_ptr<AtomicFile> plot;
  if (!o.plot.empty()) plot = std::make_unique<AtomicFile>(o.plot);
  const std::optional<double> sphere = ResolveSphere(o.sphere, layout, space).radius;
  const std::vector<int>& stuck_on = selected.stuck_on;
  // The failure sweep (worst case per number of failures, the required thrust per allocator)
  // runs beside the nominal comparison: independent work, one result whatever the order.
  const int n = layout.size();
  const int tolerate = o.tolerate.value_or(layout.mission.redundancy_level.value_or(0));
  const int sweep = std::max(o.max_failures.value_or(0), sphere ? tolerate : 0);
  const bool sweep_runs = sweep > 0 && n <= geom::kMaxAuditThrusters;
  Progress progress("compare", "failure subsets");
  std::future<alloc::FailureSweep> sweeping;
  if (sweep_runs) {
    sweeping = std::async(std::launch::async, [&] {
      alloc::FailureSweep swept = alloc::compare_under_failures(
          layout, space, failed, sweep, tolerate, o.sweep_samples,
          [&](std::size_t done, std::size_t total) { progress.Update(done, total); }, stuck_on);
      alloc::release_thread_lp_environment();  // this thread's lp allocators are gone
      return swept;
    });
  }
  const alloc::AllocatorComparison comparison =
      alloc::compare_allocators(layout, space, failed, o.samples, sphere, stuck_on);
  const geom::AttainableSet& ams = comparison.ams;
  const std::vector<alloc::AllocatorComparisonRow>& nominal = comparison.rows;
  if (plot) {
    const std::string png = AllocatorRatiosPng(layout.name, nominal);
    plot->stream().write(png.data(), static_cast<std::streamsize>(png.size()));
  }
  json out = {{"name", layout.name},
              {"space", geom::space_name(space)},
              {"failed", Ids(layout, failed)},
              {"stuck_on", Ids(layout, stuck_on)},
              {"ams_volume", ams.volume},
              {"ams_inscribed_radius", ams.inscribed_radius},
              {"allocators", AllocatorRowsJson(nominal)}};

  json worst = json::array();
  alloc::FailureSweep swept;
  if (sweep > 0 && !sweep_runs) {
    out["sweep_skipped"] = "the failure sweep takes at most " +
                           std::to_string(geom::kMaxAuditThrusters) + " thrusters, found " +
                           std::to_string(n);
  } else if (sweep_runs) {
    swept = sweeping.get();
    progress.Finish();
  }
  for (const auto& [k, per] : swept.worst) {
    if (k > o.max_failures.value_or(0)) continue;
    json list = json::array();
    for (const auto& [name, w] : per) {
      json item = {{"name", name}, {"failed", Ids(layout, geom::mask_indices(w.mask, n))}};
      if (w.exact && w.ratio.exact()) {
        item["worst_volume_ratio"] = w.ratio.lower;
      } else {
        item["worst_volume_ratio"] = nullptr;
        item["worst_volume_ratio_lower"] = w.ratio.lower;
        item["worst_volume_ratio_upper"] = w.ratio.upper;
      }
      list.push_back(item);
    }
    worst.push_back({{"failures", k}, {"allocators", list}});
  }
  out["worst_by_failures"] = worst;
  // The thrust that covers the sphere after any `tolerate` failures: sphere / worst radius. For a
  // bracket of the radius, [sphere / upper, sphere / lower]: enough at the upper end (null when
  // no ball is proven), necessary at the lower.
  json required = json::object();
  if (sphere) {
    for (const auto& [name, radius] : swept.smallest_radius) {
      const alloc::Bracket thrust = alloc::required_thrust(*sphere, radius);
      required[name] = radius.exact()
                           ? Finite(thrust.upper)
                           : json{{"lower", Finite(thrust.lower)}, {"upper", Finite(thrust.upper)}};
    }
  }
  out["required_thrust_N"] = required;
  out["tolerate"] = tolerate;
  out["sphere_radius"] = Optional(sphere);
  if (plot) plot->Commit();
  if (o.json) {
    std::cout << out.dump(2) << "\n";
    return;
  }
  PrintComparison(layout, space, failed, stuck_on, comparison, swept, sphere, tolerate, out);
}

}  // namespace

void AddAllocCommand(CLI::App& app) {
  auto o = std::make_shared<AllocOptions>();
  CLI::App* command =
      app.add_subcommand("alloc", "one allocation of a desired torque, force or wrench");
  o->layout.AddTo(*command);
  command->add_option("--allocator", o->allocator, "pinv, rpi, direct, lp, qp or enum (default lp)")
      ->check(CLI::IsMember(alloc::allocator_names()));
  command->add_option("--torque", o->torque, "desired torque X,Y,Z [N·m]");
  command->add_option("--force", o->force, "desired force X,Y,Z [N]");
  command->add_option("--wrench", o->wrench, "desired wrench Fx,Fy,Fz,Mx,My,Mz");
  AddFailOption(command, o->fail);
  command->add_option("--cost", o->cost,
                      "lp: cost per thruster c1,...,cn (default all 1: minimum fuel)");
  AddJsonFlag(command, o->json);
  command->callback([o] { RunAlloc(*o); });
}

void AddCompareCommand(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* command = app.add_subcommand(
      "compare",
      "allocators by the part of the attainable set they reach; worst case after "
      "failures; required thrust per allocator");
  o->layout.AddTo(*command);
  AddFailOption(command, o->fail);
  AddSpaceOption(command, o->space);
  command
      ->add_option("--max-failures", o->max_failures,
                   "also the worst volume ratio per number of failures up to K (0 to 64)")
      ->check(CLI::Range(0, 64));
  command
      ->add_option("--tolerate", o->tolerate,
                   "failures the required thrust must survive (default mission redundancy)")
      ->check(CLI::Range(0, 64));
  AddSphereOption(command, o->sphere);
  command->add_option("--plot", o->plot, "write the allocators' volume ratios as a PNG bar chart");
  AddSamplesOption(command, o->samples);
  command
      ->add_option(
          "--sweep-samples", o->sweep_samples,
          "demands per failure subset in the sweep, as --samples (default 40, 8 to 100000)")
      ->check(CLI::Range(8, 100000));
  AddPureOption(command, o->pure);
  AddJsonFlag(command, o->json);
  command->callback([o, command] {
    for (const char* flag : {"--space", "--max-failures", "--tolerate", "--plot"}) {
      o->other_given = o->other_given || command->get_option(flag)->count() > 0;
    }
    RunCompare(*o);
  });
}

}  // namespace thrustspace::cli
