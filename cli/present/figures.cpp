#include "cli/present/figures.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "alloc/allocator.h"
#include "alloc/attainable.h"
#include "cli/json_util.h"
#include "cli/mesh_export.h"
#include "cli/present/pure.h"
#include "geom/attainable_set.h"
#include "geom/halfspace_volume.h"
#include "geom/input_error.h"
#include "geom/mesh_file.h"
#include "render/figures.h"

namespace thrustspace::cli {

const render::Renderer3d& Renderer() {
  static const std::unique_ptr<render::Renderer3d> renderer = render::make_renderer3d();
  if (!renderer) throw std::runtime_error(render::renderer3d_unavailable_reason());
  return *renderer;
}

std::pair<int, int> ParseSize(const std::string& text, const std::string& flag) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 16 || h < 16 || w > 8192 || h > 8192) {
    throw geom::InputError(flag, "", "WIDTHxHEIGHT in pixels, each 16..8192 (e.g. 1024x1024)",
                           "\"" + text + "\"");
  }
  return {w, h};
}

render::View3d ParseView(const std::string& text, const std::string& flag) {
  try {
    return render::view_named(text);
  } catch (const std::invalid_argument& error) {
    throw geom::InputError(flag, "", error.what(), "\"" + text + "\"");
  }
}

Figure3d AmsFigure(const geom::Layout& layout, const AmsFigureOptions& o) {
  if (o.space == geom::Space::kWrench) {
    throw geom::InputError("--space", "", "torque or force (a figure is 3-D)", "wrench");
  }
  // Failures as events: the given thrusters off, then the events.
  std::vector<geom::FailureEvent> events;
  for (int i : o.failed) events.push_back({geom::FailureEvent::Kind::kThruster, i});
  events.insert(events.end(), o.events.begin(), o.events.end());
  const geom::FailureEffect effect = geom::failure_effect(layout, events);
  // An allocator commands the thrusters neither off nor stuck, with the degraded bounds, and is
  // given the demand minus the stuck jets' share (alloc::with_stuck_on).
  std::vector<int> uncommanded = effect.failed;
  uncommanded.insert(uncommanded.end(), effect.stuck_on.begin(), effect.stuck_on.end());
  const alloc::AllocationProblem problem = alloc::allocation_problem(
      geom::degraded_layout(layout, effect.degraded), o.space, uncommanded);
  geom::AttainableSetOptions ams_options;
  ams_options.space = o.space;
  ams_options.sphere_radius = o.sphere_radius;
  const geom::AttainableSet ams = geom::effect_attainable_set(layout, effect, ams_options);
  std::optional<geom::AttainableSet> nominal;
  if (!events.empty()) nominal = geom::attainable_set(layout, ams_options);
  std::string names;
  for (const std::string& name : geom::event_names(layout, events)) {
    names += (names.empty() ? "" : ",") + name;
  }
  names = "{" + names + "}";
  const bool torque = o.space == geom::Space::kTorque;
  render::AmsFigure figure;
  figure.ams = &ams;
  figure.nominal = nominal ? &*nominal : nullptr;
  figure.sphere_radius = ams_options.sphere_radius;
  figure.unit = torque ? "N·m" : "N";
  figure.axis_names = torque ? std::array<std::string, 3>{"Mx", "My", "Mz"}
                             : std::array<std::string, 3>{"Fx", "Fy", "Fz"};
  const bool only_off = effect.stuck_on.empty() && effect.degraded.empty();
  const std::string failed = events.empty() ? "" : (only_off ? ", failed " : ", after ") + names;
  figure.ams_label = std::string(torque ? "attainable torque set" : "attainable force set") +
                     (events.empty() ? "" : (only_off ? " after failing " : " after ") + names);
  figure.title = std::string(torque ? "Attainable torque set" : "Attainable force set") + " - " +
                 layout.name + failed + ": volume " + geom::format_number(ams.volume, 4) +
                 ", inscribed radius " + geom::format_number(ams.inscribed_radius, 4) + " " +
                 figure.unit;
  if (o.allocator && !ams.origin_interior) {
    figure.title += " - " + *o.allocator + " reaches nothing (origin not interior)";
  } else if (o.allocator &&
             (*o.allocator == "lp" || *o.allocator == "direct" || *o.allocator == "qp")) {
    // These reach exactly the whole attainable set (alloc/attainable.h "exact (= AMS)"): said,
    // not drawn as a sample of it.
    figure.ams_label += " = " + *o.allocator + "'s reach (exact)";
  } else if (auto pinv = o.allocator && *o.allocator == "pinv" ? alloc::pinv_halfspaces(problem)
                                                               : std::nullopt) {
    // pinv's exact polytope, drawn as that polytope (moved by the stuck jets' share).
    pinv->second += pinv->first * alloc::stuck_share(problem, effect.stuck_on);
    std::vector<Eigen::Vector3d> vertices;
    std::vector<std::array<int, 3>> triangles;
    geom::halfspace_intersection_mesh(pinv->first, pinv->second, vertices, triangles);
    render::Mesh3d mesh;
    mesh.colour = render::kReachColour;
    mesh.vertices.resize(static_cast<Eigen::Index>(vertices.size()), 3);
    for (std::size_t v = 0; v < vertices.size(); ++v) {
      mesh.vertices.row(static_cast<Eigen::Index>(v)) = vertices[v].transpose();
    }
    mesh.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      mesh.triangles.row(static_cast<Eigen::Index>(t)) << triangles[t][0], triangles[t][1],
          triangles[t][2];
    }
    figure.reach = std::move(mesh);
    figure.reach_label = "pinv reach (exact polytope)";
  } else if (o.allocator) {
    const std::unique_ptr<alloc::Allocator> allocator = alloc::with_stuck_on(
        alloc::make_allocator(*o.allocator, problem), problem, effect.stuck_on);
    const render::Mesh3d sphere_mesh = render::unit_sphere(3);
    std::vector<Eigen::Vector3d> directions;
    for (Eigen::Index i = 0; i < sphere_mesh.vertices.rows(); ++i) {
      directions.push_back(sphere_mesh.vertices.row(i).transpose());
    }
    const std::vector<double> radii = alloc::reach_radii(*allocator, ams, directions);
    figure.reach = render::radial_mesh(sphere_mesh, radii, render::kReachColour);
    figure.reach_label = std::string(allocator->name()) + " reach, sampled (" +
                         std::to_string(directions.size()) + " directions)";
  }
  Figure3d out{render::ams_scene(figure),
               {},
               ExportName(std::string("attainable ") + geom::space_name(o.space) + " set", layout,
                          effect.failed)};
  if (ams.dimension >= 2) out.exact = geom::surface_mesh(ams, "", "");
  return out;
}

std::string AmsFigurePng(const geom::Layout& layout, const AmsFigureOptions& o) {
  return Renderer().png(AmsFigure(layout, o).scene, o.view, o.width_px, o.height_px);
}

Figure3d PureFigure(const geom::Layout& layout, const PureFigureOptions& o) {
  geom::PureSetOptions options{o.kind, o.failed, o.sphere_radius};
  options.stuck_on = o.stuck_on;
  const geom::PureSet set = geom::pure_set(layout, options);
  const geom::AttainableSet shown = PureAsAttainableSet(set);
  const bool torque = o.kind == geom::PureKind::kTorque;
  const bool nominal = o.failed.empty() && o.stuck_on.empty();
  std::optional<geom::AttainableSet> context;
  std::string context_label;
  if (!nominal) {
    context = PureAsAttainableSet(geom::pure_set(layout, {o.kind, {}, std::nullopt}));
    context_label = "nominal " + PureTitle(o.kind) + " set (wireframe)";
  } else {
    geom::AttainableSetOptions all;
    all.space = torque ? geom::Space::kTorque : geom::Space::kForce;
    context = geom::attainable_set(layout, all);
    context_label = std::string("every ") + (torque ? "torque (any force)" : "force (any torque)") +
                    ", wireframe";
  }
  render::AmsFigure figure;
  figure.ams = &shown;
  figure.nominal = &*context;
  figure.nominal_label = context_label;
  figure.sphere_radius = o.sphere_radius;
  figure.unit = PureUnit(o.kind);
  figure.axis_names = torque ? std::array<std::string, 3>{"Mx", "My", "Mz"}
                             : std::array<std::string, 3>{"Fx", "Fy", "Fz"};
  const std::string failures = FailureText(layout, o.failed, o.stuck_on);
  std::string title = PureTitle(o.kind);
  title[0] = static_cast<char>(std::toupper(title[0]));
  figure.ams_label = PureTitle(o.kind) + " set" + failures + ": " + PureSummary(set);
  figure.title = title + " set - " + layout.name + failures;
  Figure3d out{
      render::ams_scene(figure), {}, ExportName(PureTitle(o.kind) + " set", layout, o.failed)};
  if (set.dimension >= 2) out.exact = geom::surface_mesh(set, "", "");
  return out;
}

std::string PureFigurePng(const geom::Layout& layout, const PureFigureOptions& o) {
  return Renderer().png(PureFigure(layout, o).scene, o.view, o.width_px, o.height_px);
}

render::Scene3d CouplingScene(const geom::Layout& layout, geom::PureKind kind,
                              const std::vector<int>& failed, const std::vector<int>& stuck_on,
                              double magnitude, CouplingSummary& summary, int subdivisions) {
  const bool torque = kind == geom::PureKind::kTorque;
  render::CouplingFigure figure;
  figure.sphere = render::unit_sphere(subdivisions);
  std::vector<Eigen::Vector3d> directions;
  for (Eigen::Index i = 0; i < figure.sphere.vertices.rows(); ++i) {
    directions.push_back(figure.sphere.vertices.row(i).transpose().normalized());
  }
  figure.values = geom::least_parasitic(layout, kind, failed, magnitude, directions, stuck_on);
  summary = CouplingSummary{};
  summary.directions = static_cast<int>(directions.size());
  for (double v : figure.values) {
    if (std::isnan(v)) {
      ++summary.boundary;
    } else if (std::isinf(v)) {
      ++summary.unreachable;
    } else if (v == 0.0) {
      ++summary.free;
    } else {
      summary.largest = std::max(summary.largest, v);
    }
  }
  figure.value_unit = torque ? "N" : "N·m";
  figure.axis_names = torque ? std::array<std::string, 3>{"Mx", "My", "Mz"}
                             : std::array<std::string, 3>{"Fx", "Fy", "Fz"};
  figure.title = "Coupling - " + layout.name + FailureText(layout, failed, stuck_on) +
                 ": least parasitic " + (torque ? "force" : "torque") + " for " +
                 geom::format_number(magnitude, 4) + " " +
                 (torque ? "N·m of torque" : "N of force") + " by direction";
  return render::coupling_scene(figure);
}

std::string CouplingFigurePng(const geom::Layout& layout, geom::PureKind kind,
                              const std::vector<int>& failed, const std::vector<int>& stuck_on,
                              double magnitude, const render::View3d& view, int width_px,
                              int height_px, CouplingSummary& summary, int subdivisions) {
  return Renderer().png(
      CouplingScene(layout, kind, failed, stuck_on, magnitude, summary, subdivisions), view,
      width_px, height_px);
}

render::Scene3d LayoutScene(const geom::Layout& layout) {
  const std::string title = "Thruster layout - " + layout.name + " (" +
                            std::to_string(layout.size()) + " thrusters" +
                            (layout.is_geometric() ? ")" : ", torque columns)");
  return render::layout_scene(layout, title);
}

std::string LayoutFigurePng(const geom::Layout& layout, const render::View3d& view, int width_px,
                            int height_px) {
  return Renderer().png(LayoutScene(layout), view, width_px, height_px);
}

}  // namespace thrustspace::cli
