#include "cli/render.h"

#include <iostream>
#include <nlohmann/json.hpp>
#include <memory>
#include <optional>

#include "cli/atomic_file.h"
#include "cli/figures.h"
#include "cli/layout_options.h"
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
  std::string view = "iso";
  std::string size = "1024x1024";
  bool json = false;
};

// Writes the PNG atomically; with --json, a summary of what was written on stdout.
void Write(const RenderOptions& o, const geom::Layout& layout, const std::string& command,
           const std::string& bytes, int width_px, int height_px, nlohmann::json extra) {
  AtomicFile file(o.out);
  file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.Commit();
  if (!o.json) return;
  nlohmann::json summary = {{"command", command},     {"layout", layout.name},
                            {"file", o.out},          {"bytes", bytes.size()},
                            {"width_px", width_px},   {"height_px", height_px},
                            {"view", o.view}};
  summary.update(extra);
  std::cout << summary.dump(2) << "\n";
}

void AddCommonFlags(CLI::App* command, RenderOptions& o) {
  o.layout.AddTo(*command);
  command->add_option("--out", o.out, "PNG file to write (atomically)")->required();
  command->add_option("--view", o.view, "iso (default), x, y, z, -x, -y, -z or AZIMUTH,ELEVATION [deg]");
  command->add_option("--size", o.size, "image size WIDTHxHEIGHT [px] (default 1024x1024)");
  command->add_flag("--json", o.json, "print a JSON summary of the figure written on stdout");
}

}  // namespace

void AddRenderCommands(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* render = app.add_subcommand(
      "render", "figure of the attainable set against the required sphere (OSMesa, off-screen PNG)");
  AddCommonFlags(render, *o);
  render->add_option("--fail", o->fail, "failed thruster ids: their set shaded, the nominal one as a wireframe");
  render->add_option("--allocator", o->allocator, "draw this allocator's set inside the AMS")
      ->check(CLI::IsMember({"pinv", "rpi", "direct", "lp", "qp"}));
  render->add_option("--sphere", o->sphere,
                     "required sphere radius (default: mission.required_torque_Nm; 0: none)")
      ->check(CLI::NonNegativeNumber);
  render->add_option("--space", o->space, "torque (default) or force")
      ->check(CLI::IsMember({"torque", "force"}));
  render->callback([o] {
    const auto [w, h] = ParseSize(o->size, "--size");
    const render::View3d view = ParseView(o->view, "--view");
    const geom::Layout layout = o->layout.Load();
    AmsFigureOptions options;
    options.space = o->space == "force" ? geom::Space::kForce : geom::Space::kTorque;
    options.failed = geom::thruster_indices(layout, o->fail, "--fail");
    options.allocator = o->allocator;
    options.sphere_radius = o->sphere;
    options.view = view;
    options.width_px = w;
    options.height_px = h;
    if (o->sphere && *o->sphere == 0.0) options.sphere_radius = -1.0;  // none
    nlohmann::json failed = nlohmann::json::array();
    for (int i : options.failed) failed.push_back(layout.thrusters[i].id);
    // The sphere drawn: --sphere, else the mission's in torque space; 0 draws none.
    double sphere = 0.0;
    if (o->sphere) {
      sphere = *o->sphere;
    } else if (options.space == geom::Space::kTorque) {
      sphere = layout.mission.required_torque_Nm.value_or(0.0);
    }
    Write(*o, layout, "render", AmsFigurePng(layout, options), w, h,
          {{"space", o->space}, {"failed", failed},
           {"allocator", o->allocator ? nlohmann::json(*o->allocator) : nlohmann::json()},
           {"sphere_radius", sphere > 0.0 ? nlohmann::json(sphere) : nlohmann::json()}});
  });

  auto l = std::make_shared<RenderOptions>();
  CLI::App* render_layout = app.add_subcommand(
      "render-layout", "figure of the spacecraft with its thrusters as arrows (off-screen PNG)");
  AddCommonFlags(render_layout, *l);
  render_layout->callback([l] {
    const auto [w, h] = ParseSize(l->size, "--size");
    const render::View3d view = ParseView(l->view, "--view");
    const geom::Layout layout = l->layout.Load();
    Write(*l, layout, "render-layout", LayoutFigurePng(layout, view, w, h), w, h,
          {{"thrusters", layout.size()}});
  });
}

}  // namespace thrustspace::cli
