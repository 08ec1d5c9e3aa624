#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace thrustspace::render {

// 3-D figures as plain data, drawn off-screen to PNG bytes by a Renderer3d (OSMesa when the build
// has it). Coordinates are in the figure's units (N·m for attainable sets, m for layouts).

struct Colour {
  double r = 0.0, g = 0.0, b = 0.0;
  double a = 1.0;  // < 1: translucent (drawn after the opaque parts, sorted back to front)
};

struct Mesh3d {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> vertices;  // V x 3
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> triangles;    // T x 3, counter-clockwise
  std::vector<Colour> vertex_colours;  // V entries, or empty for `colour` everywhere
  Colour colour;
  bool smooth = false;  // normals per vertex (spheres, arrows); per triangle otherwise
  std::string name;     // what a viewer's toggle calls it (its legend entry); empty: not toggled
};

// Line segments: points 2k and 2k + 1.
struct Lines3d {
  std::vector<Eigen::Vector3d> points;
  Colour colour;
  double width_px = 1.5;  // in output pixels
  std::string name;       // as Mesh3d::name
};

struct Label3d {
  Eigen::Vector3d position;
  std::string text;
  Colour colour{0.1, 0.1, 0.1, 1.0};
};

struct LegendItem {
  std::string text;
  Colour colour;
};

struct Axes3d {
  bool show = true;
  std::array<std::string, 3> names{"Mx", "My", "Mz"};
  std::string unit = "N·m";
};

struct Scene3d {
  std::string title;
  std::vector<Mesh3d> meshes;
  std::vector<Lines3d> lines;
  std::vector<Label3d> labels;
  std::vector<LegendItem> legend;
  Axes3d axes;
  std::optional<Eigen::AlignedBox3d> bounds;  // what to frame (and the axes' extent); default all
};

// Orthographic camera on a sphere about the scene: azimuth from +x towards +y, elevation above the
// x-y plane; +z is up (+y when looking along z).
struct View3d {
  double azimuth_deg = 35.0;
  double elevation_deg = 25.0;
};

// "iso", "x", "y", "z", "-x", "-y", "-z" (looking from that axis towards the origin), or
// "AZ,EL" in degrees. Throws std::invalid_argument naming the accepted forms.
View3d view_named(const std::string& name);

class Renderer3d {
 public:
  virtual ~Renderer3d() = default;
  virtual const char* name() const = 0;
  // PNG bytes of width x height pixels, anti-aliased by supersampling. Throws std::invalid_argument
  // for sizes outside [16, 8192] or inconsistent meshes, std::runtime_error when the backend fails.
  virtual std::string png(const Scene3d& scene, const View3d& view, int width_px,
                          int height_px) const = 0;
};

// The build's renderer, or null when it was built without OSMesa (then the reason says so).
std::unique_ptr<Renderer3d> make_renderer3d();
std::string renderer3d_unavailable_reason();

// A unit icosphere (subdivisions 0..6: 12, 42, 162, 642, 2562, 10242, 40962 vertices).
Mesh3d unit_sphere(int subdivisions);

// An arrow from `from` to `to` (shaft and head, `radius` of the shaft) as a smooth mesh.
Mesh3d arrow(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radius,
             const Colour& colour);

}  // namespace thrustspace::render
