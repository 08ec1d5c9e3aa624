#include "cli/alloc.h"

#include <cmath>
#include <cstdio>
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
#include "cli/progress.h"
#include "cli/shared_options.h"
#include "geom/audit.h"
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
  const geom::Layout layout = o.layout.Load();
  const geom::Space space = !o.torque.empty()  ? geom::Space::kTorque
                            : !o.force.empty() ? geom::Space::kForce
                                               : geom::Space::kWrench;
  const Eigen::VectorXd desired =
      space == geom::Space::kTorque  ? ParseVector(o.torque, 3, "--torque")
      : space == geom::Space::kForce ? ParseVector(o.force, 3, "--force")
                                     : ParseVector(o.wrench, 6, "--wrench");
  const std::vector<int> failed = geom::thruster_indices(layout, o.fail, "--fail");
  const alloc::AllocationProblem problem = alloc::allocation_problem(layout, space, failed);
  alloc::AllocatorOptions options;
  if (!o.cost.empty()) options.lp_cost = ParseVector(o.cost, layout.size(), "--cost");
  const std::unique_ptr<alloc::Allocator> allocator =
      alloc::make_allocator(o.allocator, problem, options);
  const alloc::Allocation a = allocator->allocate(desired);
  const char* key = space == geom::Space::kTorque  ? "achieved_torque_Nm"
                    : space == geom::Space::kForce ? "achieved_force_N"
                                                   : "achieved_wrench";
  if (o.json) {
    const json out = {{"name", layout.name},
                      {"allocator", allocator->name()},
                      {"space", geom::space_name(space)},
                      {"failed", Ids(layout, failed)},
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
};

void RunCompare(const CompareOptions& o) {
  const geom::Layout layout = o.layout.Load();
  const geom::Space space = geom::parse_space(o.space, "--space");
  const std::vector<int> failed = geom::thruster_indices(layout, o.fail, "--fail");
  std::unique_ptr<AtomicFile> plot;
  if (!o.plot.empty()) plot = std::make_unique<AtomicFile>(o.plot);
  const std::optional<double> sphere = ResolveSphere(o.sphere, layout, space).radius;
  const alloc::AllocatorComparison comparison =
      alloc::compare_allocators(layout, space, failed, o.samples, sphere);
  const geom::AttainableSet& ams = comparison.ams;
  const std::vector<alloc::AllocatorComparisonRow>& nominal = comparison.rows;
  if (plot) {
    const std::string png = AllocatorRatiosPng(layout.name, nominal);
    plot->stream().write(png.data(), static_cast<std::streamsize>(png.size()));
  }
  json out = {{"name", layout.name},
              {"space", geom::space_name(space)},
              {"failed", Ids(layout, failed)},
              {"ams_volume", ams.volume},
              {"ams_inscribed_radius", ams.inscribed_radius},
              {"allocators", AllocatorRowsJson(nominal)}};

  // Worst case per number of failures, and the required thrust per allocator.
  const int n = layout.size();
  const int tolerate = o.tolerate.value_or(layout.mission.redundancy_level.value_or(0));
  const int sweep = std::max(o.max_failures.value_or(0), sphere ? tolerate : 0);
  json worst = json::array();
  struct RadiusBracket {
    double lower = HUGE_VAL, upper = HUGE_VAL;
  };
  std::map<std::string, RadiusBracket> smallest_radius;
  if (sweep > 0 && n <= geom::kMaxAuditThrusters) {
    // At unit common max thrust for the sizing (bounds [m_i, 1], m_i = min_i / max_i).
    const geom::Layout unit = geom::unit_thrust_layout(layout);
    const std::vector<uint64_t> subsets = geom::audit_subsets(n, sweep);
    // Per number of failures and allocator: the worst subset by the proven lower ratio, and the
    // worst upper bound (for a bracket the worst subset lies between the two).
    struct Worst {
      double lower = HUGE_VAL, upper = HUGE_VAL;
      uint64_t mask = 0;
      bool exact = true;
    };
    std::map<int, std::map<std::string, Worst>> by_size;
    std::size_t done = 0;
    Progress progress("compare", "failure subsets");
    for (uint64_t mask : subsets) {
      std::vector<int> f = failed;
      for (int i : geom::mask_indices(mask, n)) f.push_back(i);
      const int k = __builtin_popcountll(mask);
      const std::vector<alloc::AllocatorComparisonRow> rows =
          alloc::compare_allocators(unit, space, f, o.sweep_samples).rows;
      for (const alloc::AllocatorComparisonRow& row : rows) {
        if (!row.reach) continue;
        const alloc::AllocatorReach& r = *row.reach;
        Worst& w = by_size[k][row.name];
        if (r.volume_ratio < w.lower) w.lower = r.volume_ratio, w.mask = mask;
        w.upper = std::min(w.upper, r.volume_ratio_upper);
        w.exact = w.exact && r.exact();
        if (k <= tolerate && r.method != "finite set") {  // enum: its covering radius instead
          RadiusBracket& b = smallest_radius[row.name];
          b.lower = std::min(b.lower, r.inscribed_radius);
          b.upper = std::min(b.upper, r.inscribed_radius_upper);
        }
      }
      progress.Update(++done, subsets.size());
    }
    progress.Finish();
    for (const auto& [k, per] : by_size) {
      if (k > o.max_failures.value_or(0)) continue;
      json entry = {{"failures", k}};
      json list = json::array();
      for (const auto& [name, w] : per) {
        json item = {{"name", name}, {"failed", Ids(layout, geom::mask_indices(w.mask, n))}};
        if (w.exact && w.lower == w.upper) {
          item["worst_volume_ratio"] = w.lower;
        } else {
          item["worst_volume_ratio"] = nullptr;
          item["worst_volume_ratio_lower"] = w.lower;
          item["worst_volume_ratio_upper"] = w.upper;
        }
        list.push_back(item);
      }
      entry["allocators"] = list;
      worst.push_back(entry);
    }
  }
  out["worst_by_failures"] = worst;
  // The thrust that covers the sphere after any `tolerate` failures: sphere / worst radius. For a
  // bracket of the radius, [sphere / upper, sphere / lower]: enough at the upper end (null when
  // no ball is proven), necessary at the lower.
  json required = json::object();
  if (sphere) {
    for (const auto& [name, radius] : smallest_radius) {
      const json enough = radius.lower > 0.0 ? json(*sphere / radius.lower) : json(nullptr);
      if (radius.lower == radius.upper) {
        required[name] = enough;
      } else {
        required[name] = {
            {"lower", radius.upper > 0.0 ? json(*sphere / radius.upper) : json(nullptr)},
            {"upper", enough}};
      }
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
  std::printf("allocators on %s (%s space; failed: %s): AMS volume %.6g, inscribed radius %.6g\n",
              layout.name.c_str(), geom::space_name(space), IdList(layout, failed).c_str(),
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
    if (r.covering_radius >= 0.0) {
      std::printf("; covering radius of the %g sphere [%.6g, %.6g] (%d demands on it)", *sphere,
                  r.covering_radius, r.covering_radius_upper, r.samples);
    }
    if (!row.skipped.empty()) std::printf(" (%s)", row.skipped.c_str());
    if (sphere && smallest_radius.count(row.name)) {
      const RadiusBracket& radius = smallest_radius[row.name];
      if (radius.lower == radius.upper && radius.lower > 0.0) {
        std::printf("; %.6g N for %g after any %d failures", *sphere / radius.lower, *sphere,
                    tolerate);
      } else if (radius.lower == radius.upper) {
        std::printf("; no thrust suffices after %d failures", tolerate);
      } else if (radius.lower > 0.0) {
        std::printf("; [%.6g, %.6g] N for %g after any %d failures", *sphere / radius.upper,
                    *sphere / radius.lower, *sphere, tolerate);
      } else {
        std::printf("; at least %.6g N for %g after any %d failures (no ball proven)",
                    radius.upper > 0.0 ? *sphere / radius.upper : HUGE_VAL, *sphere, tolerate);
      }
    }
    std::printf("\n");
  }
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
  AddJsonFlag(command, o->json);
  command->callback([o] { RunCompare(*o); });
}

}  // namespace thrustspace::cli
