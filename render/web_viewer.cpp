#include "render/web_viewer.h"

#include <cmath>
#include <fstream>
#include <iterator>

namespace thrustspace::render {

extern const char* const kViewerScript;  // viewer_js.cpp, generated from viewer/viewer.js

namespace {

using nlohmann::json;

double Rounded(double v) {
  if (v == 0.0 || !std::isfinite(v)) return std::isfinite(v) ? 0.0 : v;
  const double scale = std::pow(10.0, 6 - static_cast<int>(std::floor(std::log10(std::fabs(v)))));
  return std::round(v * scale) / scale;
}

json Rgba(const Colour& c) { return {Rounded(c.r), Rounded(c.g), Rounded(c.b), Rounded(c.a)}; }

json Point(const Eigen::Vector3d& p) { return {Rounded(p.x()), Rounded(p.y()), Rounded(p.z())}; }

Eigen::AlignedBox3d Bounds(const Scene3d& scene) {
  if (scene.bounds) return *scene.bounds;
  Eigen::AlignedBox3d box;
  for (const Mesh3d& m : scene.meshes) {
    for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) box.extend(m.vertices.row(v).transpose());
  }
  for (const Lines3d& l : scene.lines) {
    for (const Eigen::Vector3d& p : l.points) box.extend(p);
  }
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  return box;
}

bool ReadFile(const std::string& path, std::string& bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return static_cast<bool>(in) || in.eof();
}

}  // namespace

json scene_json(const Scene3d& scene, const View3d& view) {
  json meshes = json::array();
  for (const Mesh3d& m : scene.meshes) {
    json vertices = json::array(), triangles = json::array();
    for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
      for (int k = 0; k < 3; ++k) vertices.push_back(Rounded(m.vertices(v, k)));
    }
    for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
      for (int k = 0; k < 3; ++k) triangles.push_back(m.triangles(t, k));
    }
    json mesh = {{"name", m.name},
                 {"colour", Rgba(m.colour)},
                 {"smooth", m.smooth},
                 {"vertices", std::move(vertices)},
                 {"triangles", std::move(triangles)}};
    if (!m.vertex_colours.empty()) {
      json colours = json::array();
      for (const Colour& c : m.vertex_colours) {
        colours.insert(colours.end(), {Rounded(c.r), Rounded(c.g), Rounded(c.b)});
      }
      mesh["vertex_colours"] = std::move(colours);
    }
    meshes.push_back(std::move(mesh));
  }
  json lines = json::array();
  for (const Lines3d& l : scene.lines) {
    json points = json::array();
    for (const Eigen::Vector3d& p : l.points) {
      points.insert(points.end(), {Rounded(p.x()), Rounded(p.y()), Rounded(p.z())});
    }
    lines.push_back({{"name", l.name},
                     {"colour", Rgba(l.colour)},
                     {"width_px", l.width_px},
                     {"points", std::move(points)}});
  }
  json labels = json::array();
  for (const Label3d& l : scene.labels) {
    labels.push_back(
        {{"position", Point(l.position)}, {"text", l.text}, {"colour", Rgba(l.colour)}});
  }
  json legend = json::array();
  for (const LegendItem& item : scene.legend) {
    legend.push_back({{"text", item.text}, {"colour", Rgba(item.colour)}});
  }
  const Eigen::AlignedBox3d box = Bounds(scene);
  return {{"title", scene.title},
          {"view", {{"azimuth_deg", view.azimuth_deg}, {"elevation_deg", view.elevation_deg}}},
          {"axes",
           {{"show", scene.axes.show},
            {"names", {scene.axes.names[0], scene.axes.names[1], scene.axes.names[2]}},
            {"unit", scene.axes.unit}}},
          {"bounds", {{"min", Point(box.min())}, {"max", Point(box.max())}}},
          {"meshes", std::move(meshes)},
          {"lines", std::move(lines)},
          {"labels", std::move(labels)},
          {"legend", std::move(legend)}};
}

std::string scene_script(const std::string& id, const Scene3d& scene, const View3d& view) {
  // JSON is a JavaScript expression; "</" is escaped so that the text is safe inside HTML too.
  std::string data = scene_json(scene, view).dump();
  for (std::size_t at = data.find("</"); at != std::string::npos; at = data.find("</", at + 3)) {
    data.replace(at, 2, "<\\/");
  }
  return "thrustspace.scene(" + json(id).dump() + ", " + data + ");\n";
}

const std::string& viewer_script() {
  static const std::string script = kViewerScript;
  return script;
}

bool read_three_js(std::string& three_min_js, std::string& orbit_controls_js, std::string& why) {
  const std::string folder = THRUSTSPACE_THREE_JS_DIR;
  const std::string three = folder + "/three.min.js";
  const std::string orbit = folder + "/examples/js/controls/OrbitControls.js";
  if (!ReadFile(three, three_min_js)) {
    why = three + " not found (Debian package libjs-three)";
    return false;
  }
  if (!ReadFile(orbit, orbit_controls_js)) {
    why = orbit + " not found (Debian package libjs-three)";
    return false;
  }
  return true;
}

}  // namespace thrustspace::render
