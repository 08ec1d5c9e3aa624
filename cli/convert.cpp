#include "cli/convert.h"

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/atomic_file.h"
#include "cli/json_util.h"
#include "cli/layout_options.h"
#include "cli/shared_options.h"
#include "geom/effectiveness.h"
#include "geom/formats.h"
#include "geom/input_error.h"
#include "geom/layout_json.h"

namespace thrustspace::cli {
namespace {

using nlohmann::json;

struct ConvertOptions {
  std::string input;
  std::string output;
  std::string from;
  std::string to;
  geom::SceneOptions scene;
  bool json = false;
};

// The largest difference between two layouts' matrices in every space both have (NaN when the
// spaces differ).
json MatrixCheck(const geom::Layout& a, const geom::Layout& b) {
  json out = json::object();
  for (geom::Space space : {geom::Space::kTorque, geom::Space::kForce}) {
    if (!geom::has_space(a, space)) continue;
    if (!geom::has_space(b, space)) {
      out[geom::space_name(space)] = nullptr;
      continue;
    }
    const Eigen::MatrixXd ma = geom::effectiveness_matrix(a, space);
    const Eigen::MatrixXd mb = geom::effectiveness_matrix(b, space);
    double bounds = 0.0;
    for (int i = 0; i < a.size(); ++i) {
      bounds = std::max(bounds, std::abs(a.thrusters[static_cast<std::size_t>(i)].max_thrust_N -
                                         b.thrusters[static_cast<std::size_t>(i)].max_thrust_N));
      bounds = std::max(bounds, std::abs(a.thrusters[static_cast<std::size_t>(i)].min_thrust_N -
                                         b.thrusters[static_cast<std::size_t>(i)].min_thrust_N));
    }
    out[geom::space_name(space)] = (ma - mb).cwiseAbs().maxCoeff();
    out["thrust_bounds"] = bounds;
  }
  return out;
}

// The format `path` names by its extension, or nothing (then it is read as a scene).
std::optional<geom::LayoutFormat> FormatByExtension(const std::string& path) {
  try {
    return geom::format_of_path(path, false);
  } catch (const geom::InputError&) {
    return std::nullopt;
  }
}

void RunConvert(const ConvertOptions& o) {
  // Without --from, a scene (glTF, FBX, ...) is read like every command reads it.
  const std::optional<geom::LayoutFormat> by_extension =
      o.from.empty() ? FormatByExtension(o.input) : std::nullopt;
  const bool scene = o.from.empty() && !by_extension;
  const geom::LayoutFormat from = !o.from.empty() ? geom::parse_layout_format(o.from, "--from")
                                  : scene         ? geom::LayoutFormat::kThrustspace
                                                  : *by_extension;
  const std::string from_name = scene ? "scene" : geom::format_info(from).name;
  const geom::LayoutFormat to =
      o.to.empty() ? geom::format_of_path(o.output, true) : geom::parse_layout_format(o.to, "--to");
  const geom::Layout layout =
      o.from.empty() ? geom::load_layout(o.input, o.scene) : geom::import_layout(o.input, from);
  std::vector<std::string> dropped;
  const std::string text = geom::export_layout(layout, to, &dropped);
  // Read back what was written: the same thrusters, the same matrices (to rounding).
  const geom::Layout back = geom::import_layout_text(text, o.output, to);
  if (back.size() != layout.size()) {
    throw std::runtime_error("convert: the written file reads back with " +
                             std::to_string(back.size()) + " thrusters, not " +
                             std::to_string(layout.size()));
  }
  const json check = MatrixCheck(layout, back);
  AtomicFile file(o.output);
  file.stream() << text;
  file.Commit();
  if (o.json) {
    std::cout << json{{"input", o.input},           {"output", o.output},
                      {"from", from_name},          {"to", geom::format_info(to).name},
                      {"thrusters", layout.size()}, {"warnings", layout.warnings},
                      {"not_carried", dropped},     {"read_back_max_difference", check}}
                     .dump(2)
              << "\n";
    return;
  }
  std::printf("%s (%s, %d thrusters) -> %s (%s)\n", o.input.c_str(), from_name.c_str(),
              layout.size(), o.output.c_str(), geom::format_info(to).name);
  for (const std::string& w : layout.warnings) std::printf("  note: %s\n", w.c_str());
  for (const std::string& d : dropped) std::printf("  not carried: %s\n", d.c_str());
  for (const auto& [space, difference] : check.items()) {
    if (difference.is_null()) {
      std::printf("  read back: no %s space\n", space.c_str());
    } else {
      std::printf("  read back: %s differs by at most %.3g\n", space.c_str(),
                  difference.get<double>());
    }
  }
}

}  // namespace

void AddConvertCommand(CLI::App& app) {
  auto o = std::make_shared<ConvertOptions>();
  std::string formats;
  for (const geom::LayoutFormatInfo& f : geom::layout_formats()) {
    formats += (formats.empty() ? "" : ", ") + std::string(f.name) + " (" + f.extensions + ")";
  }
  CLI::App* command = app.add_subcommand("convert",
                                         "a layout to or from SDF, URDF, PX4 parameters, "
                                         "ArduPilot's factor table, Basilisk or NASA 42; "
                                         "the file written is read back and its matrices compared");
  command->add_option("IN", o->input, "layout to read (any importable format; a scene too)")
      ->required();
  command->add_option("OUT", o->output, "file to write (atomically)")->required();
  command->add_option("--from", o->from, "input format: " + formats + " (default: by extension)");
  command->add_option("--to", o->to, "output format, as --from (default: by extension)");
  AddSceneOptions(*command, o->scene);
  AddJsonFlag(command, o->json);
  command->callback([o] { RunConvert(*o); });
}

}  // namespace thrustspace::cli
