#include "cli/ams.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/mesh_export.h"
#include "cli/present/pure.h"
#include "cli/shared_options.h"
#include "geom/attainable_set.h"
#include "geom/failure_events.h"
#include "geom/input_error.h"
#include "geom/mesh_file.h"
#include "geom/polytope_check.h"
#include "geom/pure_set.h"
#include "geom/redundancy.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;

// --fail and --space, shared by the set-building commands.
struct SetOptions {
  LayoutOptions layout;
  std::string fail;
  std::string space = "torque";
  bool json = false;

  void AddTo(CLI::App& command) {
    layout.AddTo(command);
    AddFailOption(&command, fail);
    AddSpaceOption(&command, space);
    AddJsonFlag(&command, json);
  }
};

const char* Unit(geom::Space space) {
  switch (space) {
    case geom::Space::kTorque:
      return "N·m";
    case geom::Space::kForce:
      return "N";
    case geom::Space::kWrench:
      return "N·m (force scaled)";
  }
  return "";
}

struct AmsOptions {
  SetOptions set;
  std::optional<std::string> pure;
  bool space_or_scale_given = false;  // --pure slices the wrench set: neither applies
  bool strict = false;
  std::optional<double> sphere;
  double force_scale_m = 1.0;
  bool vertices = false;
  bool verify = false;
  std::optional<std::string> export_path;
};

void PrintExported(const std::vector<std::string>& paths) {
  for (const std::string& path : paths) std::printf("  exported %s\n", path.c_str());
}

// ams --pure: the pure-torque or pure-force slice of the wrench set.
int RunPure(const AmsOptions& o, const geom::Layout& loaded) {
  if (o.space_or_scale_given) {
    throw geom::InputError("--pure", "",
                           "no --space or --force-scale beside it (the pure sets are "
                           "slices of the wrench set, in N·m and N)",
                           "--space or --force-scale");
  }
  // Degraded thrusters: the layout's bounds scaled; stuck-on ones held at max.
  const SelectedFailures selected = SelectFailures(loaded, o.set.fail);
  const geom::Layout& layout = selected.layout;
  geom::PureSetOptions options;
  options.kind = geom::parse_pure_kind(*o.pure, "--pure");
  options.failed = selected.failed;
  options.stuck_on = selected.stuck_on;
  const RequiredSphere sphere = ResolvePureSphere(o.sphere, layout, options.kind);
  options.sphere_radius = sphere.radius;
  const geom::PureSet set = geom::pure_set(layout, options);
  const int verdict = o.strict && set.sphere_covered && !*set.sphere_covered ? 1 : 0;
  const std::vector<std::string> exported =
      o.export_path ? WriteMeshFiles(geom::surface_mesh(set, "--export", ""), *o.export_path,
                                     ExportName(PureTitle(set.kind) + " set", layout, set.failed))
                    : std::vector<std::string>{};
  if (o.set.json) {
    json out = {{"name", layout.name}};
    out.update(PureSetJson(layout, set, sphere.source));
    if (o.export_path) out["exported"] = exported;
    std::cout << out.dump(2) << "\n";
    return verdict;
  }
  const char* unit = PureUnit(set.kind);
  std::cout << PureTitle(set.kind) << " set of " << layout.name << " (" << layout.size()
            << " thrusters; failed: " << (set.failed.empty() ? "none" : IdList(layout, set.failed))
            << (set.stuck_on.empty() ? "" : "; stuck on: " + IdList(layout, set.stuck_on))
            << "): the "
            << (set.kind == geom::PureKind::kTorque ? "torques with zero net force"
                                                    : "forces with zero torque")
            << ", exact\n";
  std::printf("  %s\n", PureSummary(set).c_str());
  std::printf("  wrench set rank %d; %s; %d facets, %d vertices\n", set.wrench_rank,
              geom::pure_method_name(set.method), set.facets,
              static_cast<int>(set.vertices.cols()));
  if (set.status == geom::PureStatus::kFlat && set.dimension == 2) {
    std::printf("  in the plane with normal (%.6g, %.6g, %.6g): nothing along that normal\n",
                set.plane_normal[0], set.plane_normal[1], set.plane_normal[2]);
  }
  if (set.sphere_radius) {
    std::printf("  required sphere %.10g %s (%s): %s\n", *set.sphere_radius, unit,
                sphere.source.c_str(), *set.sphere_covered ? "covered" : "NOT covered");
  }
  PrintExported(exported);
  if (o.vertices) {
    std::cout << "  vertices:\n";
    for (int v = 0; v < set.vertices.cols(); ++v) {
      std::printf("    %4d %12.6g %12.6g %12.6g\n", v, set.vertices(0, v), set.vertices(1, v),
                  set.vertices(2, v));
    }
    std::cout << "  facets (unit normal, offset):\n";
    for (int f = 0; f < set.facets; ++f) {
      std::printf("    %9.5f %9.5f %9.5f  %10.6g\n", set.facet_normals(0, f),
                  set.facet_normals(1, f), set.facet_normals(2, f), set.facet_offsets[f]);
    }
  }
  return verdict;
}

// Returns the exit code: 1 with --strict when the required sphere is not covered.
int RunAms(const AmsOptions& o) {
  CheckExportPath(o.export_path);
  const geom::Layout loaded = o.set.layout.Load();
  if (o.pure) return RunPure(o, loaded);
  // --fail takes every failure event here: thrusters off, stuck on, degraded, group events.
  const std::vector<geom::FailureEvent> events =
      geom::parse_failure_events(loaded, o.set.fail, "--fail");
  const geom::FailureEffect effect = geom::failure_effect(loaded, events);
  const geom::Layout layout = geom::degraded_layout(loaded, effect.degraded);
  geom::AttainableSetOptions options;
  options.space = geom::parse_space(o.set.space, "--space");
  if (o.export_path && options.space == geom::Space::kWrench) {
    throw geom::InputError("--export", "",
                           "a 3-D set to write as a mesh (--space torque or force, or --pure)",
                           "--space wrench (6-D)");
  }
  options.failed = effect.failed;
  options.stuck_on = effect.stuck_on;
  options.force_scale_m = o.force_scale_m;
  const RequiredSphere sphere = ResolveSphere(o.sphere, layout, options.space);
  options.sphere_radius = sphere.radius;
  const std::string& sphere_source = sphere.source;
  const geom::AttainableSet set = geom::attainable_set(layout, options);
  const int verdict = o.strict && set.sphere_covered && !*set.sphere_covered ? 1 : 0;
  std::optional<geom::PolytopeCheck> check;
  if (o.verify) {
    check = geom::check_attainable_set(layout, options);
    if (!check->ok()) throw std::logic_error("ams --verify: " + check->message);
  }
  const std::vector<std::string> exported =
      o.export_path
          ? WriteMeshFiles(
                geom::surface_mesh(set, "--export", ""), *o.export_path,
                ExportName(std::string("attainable ") + geom::space_name(set.space) + " set",
                           layout, set.failed))
          : std::vector<std::string>{};

  if (o.set.json) {
    json facets = json::array();
    for (const geom::AttainableFacet& f : set.facets) {
      json facet = {{"normal", Vector(f.normal)},
                    {"offset", f.offset},
                    {"at_max", Ids(layout, f.at_max)},
                    {"at_min", Ids(layout, f.at_min)},
                    {"free", Ids(layout, f.free)}};
      if (!f.vertices.empty()) facet["vertices"] = f.vertices;
      facets.push_back(facet);
    }
    const json out = {{"name", layout.name},
                      {"space", geom::space_name(set.space)},
                      {"failed", Ids(layout, set.failed)},
                      {"stuck_on", Ids(layout, set.stuck_on)},
                      {"degraded", Ids(layout, effect.degraded)},
                      {"events", geom::event_names(layout, events)},
                      {"ambient_dimension", set.ambient_dimension},
                      {"dimension", set.dimension},
                      {"generators", set.generators},
                      {"volume", set.volume},
                      {"measure", set.measure},
                      {"origin_interior", set.origin_interior},
                      {"inscribed_radius", set.inscribed_radius},
                      {"sphere_radius", Optional(set.sphere_radius)},
                      {"sphere_covered", Optional(set.sphere_covered)},
                      {"sphere_source", sphere_source},
                      {"force_scale_m",
                       set.space == geom::Space::kWrench ? json(set.force_scale_m) : json(nullptr)},
                      {"facet_count", set.facets.size()},
                      {"vertex_count", Optional(geom::vertex_count(set))},
                      {"facets", facets},
                      {"vertices", Columns(set.vertices)}};
    json with_check = out;
    if (o.export_path) with_check["exported"] = exported;
    if (check) {
      with_check["verified"] = {{"closed_form", check->closed_form_matches},
                                {"mesh_closed", Optional(check->mesh_closed)},
                                {"mesh_volume", Optional(check->mesh_volume_matches)},
                                {"facets_planar_convex", Optional(check->facets_planar_convex)},
                                {"hull", Optional(check->hull_matches)}};
    }
    std::cout << with_check.dump(2) << "\n";
    return verdict;
  }
  const char* unit = Unit(set.space);
  std::cout << "attainable " << geom::space_name(set.space) << " set of " << layout.name << " ("
            << layout.size()
            << " thrusters; failed: " << (set.failed.empty() ? "none" : IdList(layout, set.failed))
            << (set.stuck_on.empty() ? "" : "; stuck on: " + IdList(layout, set.stuck_on))
            << (effect.degraded.empty() ? "" : "; degraded: " + IdList(layout, effect.degraded))
            << ")\n";
  if (!set.stuck_on.empty()) {
    std::cout << "  stuck-on thrusters at max thrust: the others' set shifted by their "
              << geom::space_name(set.space) << "; zero " << geom::space_name(set.space)
              << " needs the origin inside it\n";
  }
  std::cout << "  dimension " << set.dimension << " of " << set.ambient_dimension << "; "
            << set.generators << " distinct generator directions; " << set.facets.size()
            << " facets, ";
  const std::optional<long long> vertices = geom::vertex_count(set);
  if (!vertices) {
    std::cout << "vertices not counted (6-D, not in general position)\n";
  } else if (set.ambient_dimension == 6) {
    std::cout << *vertices << " vertices (not listed in 6-D)\n";
  } else {
    std::cout << *vertices << " vertices\n";
  }
  if (set.dimension == set.ambient_dimension) {
    std::printf("  volume %.10g (%s)^%d\n", set.volume, unit, set.ambient_dimension);
  } else {
    const char* what = set.dimension == 2 ? "area" : set.dimension == 1 ? "length" : "measure";
    std::printf("  flat: volume 0; %s %.10g\n", what, set.measure);
  }
  std::printf("  origin interior: %s; inscribed radius %.10g %s\n",
              set.origin_interior ? "yes" : "no", set.inscribed_radius, unit);
  if (set.space == geom::Space::kWrench) {
    std::printf("  force rows scaled by %g m\n", set.force_scale_m);
  }
  if (set.sphere_radius) {
    std::printf("  required sphere %.10g %s (%s): %s\n", *set.sphere_radius, unit,
                sphere_source.c_str(), *set.sphere_covered ? "covered" : "NOT covered");
  }
  if (check) {
    std::cout << "  verified: closed-form volume equal";
    if (check->mesh_volume_matches) std::cout << "; CGAL mesh closed, convex, same volume";
    if (check->hull_matches) {
      std::cout << "; hull of all corner images has the same " << check->hull_vertices
                << " vertices";
    }
    std::cout << "\n";
  }
  PrintExported(exported);
  if (o.vertices) {
    std::cout << "  vertices:\n";
    for (int v = 0; v < set.vertices.cols(); ++v) {
      std::printf("    %4d", v);
      for (int k = 0; k < set.vertices.rows(); ++k) std::printf(" %12.6g", set.vertices(k, v));
      std::printf("\n");
    }
    std::cout << "  facets (unit normal, offset; thrusters at max / at min / free):\n";
    for (const geom::AttainableFacet& f : set.facets) {
      std::printf("    ");
      for (int k = 0; k < f.normal.size(); ++k) std::printf("%9.5f ", f.normal[k]);
      std::printf(" %10.6g  max %s min %s free %s\n", f.offset, IdList(layout, f.at_max).c_str(),
                  IdList(layout, f.at_min).c_str(), IdList(layout, f.free).c_str());
    }
  }
  return verdict;
}

// Returns the exit code: 1 with --strict when the mission's redundancy level is not met.
int RunRedundancy(const SetOptions& o, bool strict) {
  const geom::Layout layout = o.layout.Load();
  const geom::Space space = geom::parse_space(o.space, "--space");
  // Every failure event: a stuck-on jet is out of control as an off one is (its torque, which
  // the others must cancel, is ams's shifted set); a degraded jet keeps its direction, so the
  // hyperplane counts do not change.
  const std::vector<geom::FailureEvent> events =
      geom::parse_failure_events(layout, o.fail, "--fail");
  const geom::FailureEffect effect = geom::failure_effect(layout, events);
  std::vector<int> failed = effect.failed;
  failed.insert(failed.end(), effect.stuck_on.begin(), effect.stuck_on.end());
  std::sort(failed.begin(), failed.end());
  const geom::Redundancy r = geom::redundancy(layout, space, failed);
  const bool asked = layout.mission.redundancy_level && space == geom::Space::kTorque;
  const int verdict = strict && asked && r.level < *layout.mission.redundancy_level ? 1 : 0;
  if (o.json) {
    json critical = json::array();
    for (const geom::CriticalHyperplane& h : r.critical) {
      critical.push_back({{"normal", Vector(h.normal)},
                          {"in_plane", Ids(layout, h.in_plane)},
                          {"weak_side", Ids(layout, h.weak_side)}});
    }
    json cuts = json::array();
    for (const auto& cut : r.minimal_cut_sets) cuts.push_back(Ids(layout, cut));
    const json out = {{"name", layout.name},
                      {"space", geom::space_name(space)},
                      {"failed", Ids(layout, effect.failed)},
                      {"stuck_on", Ids(layout, effect.stuck_on)},
                      {"degraded", Ids(layout, effect.degraded)},
                      {"rank", r.rank},
                      {"redundancy_level", r.level},
                      {"positively_spanning", r.positively_spanning},
                      {"hyperplanes_checked", r.hyperplanes},
                      {"critical_hyperplanes", critical},
                      {"minimal_cut_sets", cuts}};
    std::cout << out.dump(2) << "\n";
    return verdict;
  }
  std::cout << "redundancy of " << layout.name << " in " << geom::space_name(space) << " space"
            << (effect.failed.empty() ? "" : " after failing " + IdList(layout, effect.failed))
            << "\n";
  if (!effect.stuck_on.empty()) {
    std::cout << "  of the thrusters still controlled: " << IdList(layout, effect.stuck_on)
              << " stuck on (their torque must be cancelled: ams --fail gives the shifted set)\n";
  }
  std::cout << "  rank " << r.rank << " of " << r.dimension << "; " << r.hyperplanes
            << " hyperplanes spanned by columns checked exactly\n";
  std::cout << "  redundancy level " << r.level
            << (r.positively_spanning ? " (positively spanning)" : " (NOT positively spanning)")
            << "\n";
  if (r.level >= 0 && asked) {
    std::cout << "  mission asks for " << *layout.mission.redundancy_level << ": "
              << (r.level >= *layout.mission.redundancy_level ? "met" : "NOT met") << "\n";
  }
  const std::size_t shown = std::min<std::size_t>(r.critical.size(), 12);
  std::cout << "  critical hyperplanes (" << r.critical.size() << "; weak side has " << r.level + 1
            << " thrusters):\n";
  for (std::size_t k = 0; k < shown; ++k) {
    const geom::CriticalHyperplane& h = r.critical[k];
    std::cout << "    spanned by " << IdList(layout, h.in_plane) << ", weak side "
              << IdList(layout, h.weak_side) << "\n";
  }
  if (shown < r.critical.size()) std::cout << "    ... (--json lists all)\n";
  std::cout << "  minimal cut sets (" << r.minimal_cut_sets.size() << "):";
  for (const auto& cut : r.minimal_cut_sets) std::cout << " " << IdList(layout, cut);
  std::cout << "\n";
  return verdict;
}

}  // namespace

void AddAmsCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<AmsOptions>();
  CLI::App* command = app.add_subcommand(
      "ams",
      "the exact attainable set (zonotope): volume, facets, vertices, inscribed radius, "
      "required-sphere coverage");
  options->set.AddTo(*command);
  AddSphereOption(command, options->sphere);
  command->add_option("--force-scale", options->force_scale_m,
                      "wrench space: metres that force rows are multiplied by, so force and "
                      "torque share N·m (default 1)");
  AddPureOption(command, options->pure);
  command->add_flag("--vertices", options->vertices, "list vertices and facets");
  AddExportOption(command, options->export_path);
  command->add_flag("--verify", options->verify,
                    "cross-check exactly: closed-form volume, CGAL mesh of the facets, and (up to "
                    "14 thrusters) CGAL's hull of all corner images; exit 4 on any difference");
  AddStrictFlag(command, options->strict, "the required sphere is not covered");
  command->callback([options, command, &exit_code] {
    options->space_or_scale_given = command->get_option("--space")->count() > 0 ||
                                    command->get_option("--force-scale")->count() > 0;
    exit_code = RunAms(*options);
  });
}

void AddRedundancyCommand(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<SetOptions>();
  auto strict = std::make_shared<bool>(false);
  CLI::App* command =
      app.add_subcommand("redundancy",
                         "Crawford's hyperplane-cut test, exact: redundancy level, critical "
                         "hyperplanes, minimal cut sets");
  options->AddTo(*command);
  AddStrictFlag(command, *strict, "the mission's redundancy level is not met");
  command->callback(
      [options, strict, &exit_code] { exit_code = RunRedundancy(*options, *strict); });
}

}  // namespace thrustspace::cli
