#include "cli/render.h"

#include <iostream>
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
};

void Write(const std::string& path, const std::string& bytes) {
  AtomicFile file(path);
  file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.Commit();
}

void AddCommonFlags(CLI::App* command, RenderOptions& o) {
  o.layout.AddTo(*command);
  command->add_option("--out", o.out, "PNG file to write (atomically)")->required();
  command->add_option("--view", o.view, "iso (default), x, y, z, -x, -y, -z or AZIMUTH,ELEVATION [deg]");
  command->add_option("--size", o.size, "image size WIDTHxHEIGHT [px] (default 1024x1024)");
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
    Write(o->out, AmsFigurePng(layout, options));
  });

  auto l = std::make_shared<RenderOptions>();
  CLI::App* render_layout = app.add_subcommand(
      "render-layout", "figure of the spacecraft with its thrusters as arrows (off-screen PNG)");
  AddCommonFlags(render_layout, *l);
  render_layout->callback([l] {
    const auto [w, h] = ParseSize(l->size, "--size");
    const render::View3d view = ParseView(l->view, "--view");
    const geom::Layout layout = l->layout.Load();
    Write(l->out, LayoutFigurePng(layout, view, w, h));
  });
}

}  // namespace thrustspace::cli
