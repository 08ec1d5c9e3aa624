#include "render/scene3d.h"

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "geom/icosphere.h"
#include "geom/plugin.h"
#include "render/internal/osmesa_renderer.h"

namespace thrustspace::render {

View3d view_named(const std::string& name) {
  if (name == "iso") return {35.0, 25.0};
  if (name == "x") return {0.0, 0.0};
  if (name == "-x") return {180.0, 0.0};
  if (name == "y") return {90.0, 0.0};
  if (name == "-y") return {-90.0, 0.0};
  if (name == "z") return {-90.0, 90.0};
  if (name == "-z") return {-90.0, -90.0};
  std::istringstream in(name);
  View3d view;
  char comma = 0;
  if (in >> view.azimuth_deg >> comma >> view.elevation_deg && comma == ',' && in.peek() == EOF &&
      std::isfinite(view.azimuth_deg) && std::abs(view.elevation_deg) <= 90.0) {
    return view;
  }
  throw std::invalid_argument(
      "a view: iso, x, y, z, -x, -y, -z or AZIMUTH,ELEVATION in degrees "
      "(elevation within +-90), not \"" +
      name + "\"");
}

namespace {

// The OSMesa plugin, loaded once on first use and never unloaded (geom/plugin.h).
struct OsMesaPlugin {
  Renderer3d* (*make)() = nullptr;
  std::string error;
};

[[maybe_unused]] OsMesaPlugin LoadOsMesaPlugin() {
  OsMesaPlugin plugin;
  void* entry = geom::plugin_entry(internal::kOsMesaPluginFile, internal::kOsMesaPluginEntry,
                                   reinterpret_cast<const void*>(&make_renderer3d), plugin.error);
  if (entry == nullptr) {
    plugin.error += " - 3-D figures are off";
    return plugin;
  }
  plugin.make = reinterpret_cast<Renderer3d* (*)()>(entry);
  return plugin;
}

const OsMesaPlugin& Plugin() {
#ifdef THRUSTSPACE_HAS_OSMESA
  static const OsMesaPlugin plugin = LoadOsMesaPlugin();
#else
  static const OsMesaPlugin plugin{
      nullptr,
      "this build has no OSMesa (install libosmesa6-dev and reconfigure) - 3-D figures are off"};
#endif
  return plugin;
}

}  // namespace

std::unique_ptr<Renderer3d> make_renderer3d() {
  const OsMesaPlugin& plugin = Plugin();
  return plugin.make ? std::unique_ptr<Renderer3d>(plugin.make()) : nullptr;
}

std::string renderer3d_unavailable_reason() { return Plugin().make ? "" : Plugin().error; }

Mesh3d unit_sphere(int subdivisions) {
  const geom::Icosphere sphere = geom::icosphere(subdivisions);
  Mesh3d mesh;
  mesh.smooth = true;
  mesh.vertices.resize(static_cast<Eigen::Index>(sphere.vertices.size()), 3);
  for (std::size_t i = 0; i < sphere.vertices.size(); ++i) {
    mesh.vertices.row(i) = sphere.vertices[i].transpose();
  }
  mesh.triangles.resize(static_cast<Eigen::Index>(sphere.triangles.size()), 3);
  for (std::size_t i = 0; i < sphere.triangles.size(); ++i) {
    const auto& [a, b, c] = sphere.triangles[i];
    mesh.triangles.row(i) << a, b, c;
  }
  return mesh;
}

Mesh3d arrow(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radius,
             const Colour& colour) {
  const Eigen::Vector3d axis = to - from;
  const double length = axis.norm();
  if (!(length > 0.0) || !(radius > 0.0))
    throw std::invalid_argument("an arrow needs a length and a radius");
  const Eigen::Vector3d w = axis / length;
  const Eigen::Vector3d helper =
      std::abs(w.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = w.cross(helper).normalized(), v = w.cross(u);
  const int sides = 24;
  const double head = std::min(0.3 * length, 6.0 * radius);
  const Eigen::Vector3d neck = to - head * w;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> faces;
  // Rings: shaft start, shaft end, head base (wider); then tip and the two cap centres.
  for (const auto& [centre, r] :
       {std::pair{from, radius}, std::pair{neck, radius}, std::pair{neck, 2.5 * radius}}) {
    for (int k = 0; k < sides; ++k) {
      const double a = 2.0 * M_PI * k / sides;
      points.push_back(centre + r * (std::cos(a) * u + std::sin(a) * v));
    }
  }
  const int tip = static_cast<int>(points.size());
  points.push_back(to);
  const int base_centre = tip + 1;
  points.push_back(from);
  const int neck_centre = tip + 2;
  points.push_back(neck);
  for (int k = 0; k < sides; ++k) {
    const int a = k, b = (k + 1) % sides;
    faces.push_back({a, b, sides + b});
    faces.push_back({a, sides + b, sides + a});
    faces.push_back({2 * sides + a, 2 * sides + b, tip});
    faces.push_back({base_centre, b, a});
    faces.push_back({neck_centre, 2 * sides + a, 2 * sides + b});
  }
  Mesh3d mesh;
  mesh.colour = colour;
  mesh.smooth = false;
  mesh.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) mesh.vertices.row(i) = points[i].transpose();
  mesh.triangles.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i)
    mesh.triangles.row(i) << faces[i][0], faces[i][1], faces[i][2];
  return mesh;
}

}  // namespace thrustspace::render
