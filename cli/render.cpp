#include "cli/render.h"

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "alloc/allocator.h"
#include "cli/atomic_file.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/mesh_export.h"
#include "cli/present/figures.h"
#include "cli/shared_options.h"
#include "geom/failure_events.h"
#include "geom/input_error.h"

namespace thrustspace::cli {
namespace {

struct RenderOptions {
  LayoutOptions layout;
  std::string out;
  std::string fail;
  std::optional<std::string> allocator;
  std::optional<double> sphere;
  std::string space = "torque";
  std::optional<std::string> pure;
  std::optional<std::string> coupling;
  std::optional<std::string> export_path;
  std::string view = "iso";
  std::string size = kDefaultFigureSize;
  bool json = false;
};

// Writes the PNG atomically (and with --export the exact set's mesh); with --json, a summary of
// what was written on stdout.
void Write(const RenderOptions& o, const geom::Layout& layout, const std::string& command,
           const std::string& bytes, int width_px, int height_px, nlohmann::json extra,
           const Figure3d* figure = nullptr) {
  if (o.export_path && figure && figure->exact.empty()) {
    throw geom::InputError("--export", "", "a set of dimension 2 or 3 to write as a mesh",
                           "a set of dimension below 2");
  }
  AtomicFile file(o.out);
  file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const std::vector<std::string> exported =
      o.export_path && figure ? WriteMeshFiles(figure->exact, *o.export_path, figure->exact_name)
                              : std::vector<std::string>{};
  file.Commit();
  if (!o.json) return;
  nlohmann::json summary = {
      {"command", command},   {"layout", layout.name},  {"file", o.out}, {"bytes", bytes.size()},
      {"width_px", width_px}, {"height_px", height_px}, {"view", o.view}};
  if (o.export_path) summary["exported"] = exported;
  summary.update(extra);
  std::cout << summary.dump(2) << "\n";
}

void AddCommonFlags(CLI::App* command, RenderOptions& o) {
  o.layout.AddTo(*command);
  command->add_option("--out", o.out, "PNG file to write (atomically)")->required();
  command->add_option("--view", o.view,
                      "iso (default), x, y, z, -x, -y, -z or AZIMUTH,ELEVATION [deg]");
  AddFigureSizeOption(command, o.size);
  AddJsonFlag(command, o.json, "a JSON summary of the figure written");
}

}  // namespace

void AddRenderCommands(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* render = app.add_subcommand(
      "render",
      "figure of the attainable set against the required sphere (OSMesa, off-screen PNG)");
  AddCommonFlags(render, *o);
  AddFailOption(render, o->fail, "their set shaded, the nominal one as a wireframe");
  render->add_option("--allocator", o->allocator, "draw this allocator's set inside the AMS")
      ->check(CLI::IsMember(alloc::allocator_names()));
  AddSphereOption(render, o->sphere);
  AddSpaceOption(render, o->space, /*three_d=*/true);
  AddPureOption(render, o->pure);
  AddExportOption(render, o->export_path);
  render
      ->add_option("--coupling", o->coupling,
                   "'torque' or 'force': the coupling figure instead, the least parasitic force "
                   "(torque) that a torque (force) demand of the --sphere magnitude costs, by "
                   "direction (default magnitude: the mission's required torque or force)")
      ->check(CLI::IsMember({"torque", "force"}));
  render->callback([o, render] {
    const auto [w, h] = ParseSize(o->size, "--size");
    const render::View3d view = ParseView(o->view, "--view");
    CheckOutputFile(o->out);  // before the work: a bad --out fails at once
    CheckExportPath(o->export_path);
    const geom::Layout layout = o->layout.Load();
    if (o->coupling) {
      if (o->pure || render->get_option("--space")->count() > 0 || o->allocator || o->export_path) {
        throw geom::InputError("--coupling", "",
                               "no --pure, --space, --allocator or --export beside it",
                               "one of them");
      }
      const geom::PureKind kind = geom::parse_pure_kind(*o->coupling, "--coupling");
      const std::optional<double> magnitude = ResolvePureSphere(o->sphere, layout, kind).radius;
      if (!magnitude) {
        throw geom::InputError("--coupling", "",
                               std::string("a demand magnitude: --sphere R or ") +
                                   (kind == geom::PureKind::kTorque ? "mission.required_torque_Nm"
                                                                    : "mission.required_force_N"),
                               "none");
      }
      const SelectedFailures selected = SelectFailures(layout, o->fail);
      const std::vector<int>& failed = selected.failed;
      CouplingSummary summary;
      const std::string png = CouplingFigurePng(selected.layout, kind, failed, selected.stuck_on,
                                                *magnitude, view, w, h, summary);
      Write(*o, layout, "render", png, w, h,
            {{"coupling", *o->coupling},
             {"failed", Ids(layout, failed)},
             {"stuck_on", Ids(layout, selected.stuck_on)},
             {"magnitude", *magnitude},
             {"directions", summary.directions},
             {"free_directions", summary.free},
             {"unreachable_directions", summary.unreachable},
             {"boundary_directions", summary.boundary},
             {"largest_parasitic", summary.largest}});
      return;
    }
    if (o->pure) {
      if (render->get_option("--space")->count() > 0 || o->allocator) {  // --pure
        throw geom::InputError("--pure", "", "no --space or --allocator beside it", "one of them");
      }
      PureFigureOptions options;
      options.kind = geom::parse_pure_kind(*o->pure, "--pure");
      const SelectedFailures selected = SelectFailures(layout, o->fail);
      options.failed = selected.failed;
      options.stuck_on = selected.stuck_on;
      options.sphere_radius = ResolvePureSphere(o->sphere, layout, options.kind).radius;
      options.view = view;
      options.width_px = w;
      options.height_px = h;
      const Figure3d figure = PureFigure(selected.layout, options);
      Write(*o, layout, "render", Renderer().png(figure.scene, view, w, h), w, h,
            {{"pure", *o->pure},
             {"failed", Ids(layout, options.failed)},
             {"stuck_on", Ids(layout, options.stuck_on)},
             {"sphere_radius",
              options.sphere_radius ? nlohmann::json(*options.sphere_radius) : nlohmann::json()}},
            &figure);
      return;
    }
    AmsFigureOptions options;
    options.space = o->space == "force" ? geom::Space::kForce : geom::Space::kTorque;
    // The AMS figure takes every failure event: stuck-on jets shift the set, degraded ones shrink.
    options.events = geom::parse_failure_events(layout, o->fail, "--fail");
    options.allocator = o->allocator;
    options.sphere_radius = ResolveSphere(o->sphere, layout, options.space).radius;
    options.view = view;
    options.width_px = w;
    options.height_px = h;
    nlohmann::json failed = nlohmann::json::array();
    for (int i : geom::failure_effect(layout, options.events).failed) {
      failed.push_back(layout.thrusters[i].id);
    }
    const Figure3d figure = AmsFigure(layout, options);
    Write(*o, layout, "render", Renderer().png(figure.scene, view, w, h), w, h,
          {{"space", o->space},
           {"failed", failed},
           {"events", geom::event_names(layout, options.events)},
           {"allocator", o->allocator ? nlohmann::json(*o->allocator) : nlohmann::json()},
           {"sphere_radius",
            options.sphere_radius ? nlohmann::json(*options.sphere_radius) : nlohmann::json()}},
          &figure);
  });

  auto l = std::make_shared<RenderOptions>();
  CLI::App* render_layout = app.add_subcommand(
      "render-layout", "figure of the spacecraft with its thrusters as arrows (off-screen PNG)");
  AddCommonFlags(render_layout, *l);
  render_layout->callback([l] {
    const auto [w, h] = ParseSize(l->size, "--size");
    const render::View3d view = ParseView(l->view, "--view");
    CheckOutputFile(l->out);
    const geom::Layout layout = l->layout.Load();
    Write(*l, layout, "render-layout", LayoutFigurePng(layout, view, w, h), w, h,
          {{"thrusters", layout.size()}});
  });
}

}  // namespace thrustspace::cli
