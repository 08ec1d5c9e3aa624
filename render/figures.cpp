#include "render/figures.h"

#include <Eigen/Dense>
#include <cmath>
#include <set>
#include <stdexcept>

#include "geom/effectiveness.h"
#include "geom/input_error.h"
#include "geom/mesh_file.h"

namespace thrustspace::render {
namespace {

bool Inside(const geom::AttainableSet& set, const Eigen::Vector3d& p) {
  if (set.dimension < 3) return false;
  for (const geom::AttainableFacet& f : set.facets) {
    if (f.normal.dot(p) > f.offset) return false;
  }
  return true;
}

Colour Palette(std::size_t k) {
  static const Colour colours[] = {
      {0.000, 0.447, 0.698}, {0.835, 0.369, 0.000}, {0.000, 0.620, 0.451}, {0.800, 0.475, 0.655},
      {0.902, 0.624, 0.000}, {0.337, 0.706, 0.914}, {0.600, 0.600, 0.100}, {0.200, 0.200, 0.200}};
  return colours[k % 8];
}

Mesh3d Box(const Eigen::AlignedBox3d& box, const Colour& colour) {
  Mesh3d mesh;
  mesh.colour = colour;
  mesh.vertices.resize(8, 3);
  for (int k = 0; k < 8; ++k) {
    mesh.vertices.row(k) << (k & 1 ? box.max().x() : box.min().x()),
        (k & 2 ? box.max().y() : box.min().y()), (k & 4 ? box.max().z() : box.min().z());
  }
  mesh.triangles.resize(12, 3);
  mesh.triangles << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2,
      2, 4, 6, 1, 3, 5, 3, 7, 5;
  return mesh;
}

}  // namespace

Mesh3d polytope_mesh(const geom::AttainableSet& set, const Colour& colour) {
  Mesh3d mesh;
  mesh.colour = colour;
  if (set.ambient_dimension == 3 && set.dimension >= 2) {
    geom::BodyMesh surface = geom::surface_mesh(set, "", "");
    mesh.vertices = std::move(surface.vertices_m);
    mesh.triangles = std::move(surface.triangles);
  } else {
    mesh.vertices = set.vertices.transpose();
  }
  return mesh;
}

Lines3d polytope_edges(const geom::AttainableSet& set, const Colour& colour, double width_px) {
  Lines3d lines{{}, colour, width_px, ""};
  const auto point = [&](int i) { return Eigen::Vector3d(set.vertices.col(i)); };
  std::set<std::pair<int, int>> seen;
  const auto edge = [&](int a, int b) {
    if (seen.insert(std::minmax(a, b)).second) {
      lines.points.push_back(point(a));
      lines.points.push_back(point(b));
    }
  };
  if (set.dimension == 3) {
    for (const geom::AttainableFacet& f : set.facets) {
      for (std::size_t k = 0; k < f.vertices.size(); ++k) {
        edge(f.vertices[k], f.vertices[(k + 1) % f.vertices.size()]);
      }
    }
  } else if (set.vertices.cols() >= 2) {
    const int v = static_cast<int>(set.vertices.cols());
    for (int k = 0; k + 1 < v; ++k) edge(k, k + 1);
    if (set.dimension == 2) edge(v - 1, 0);
  }
  return lines;
}

Mesh3d radial_mesh(const Mesh3d& sphere, const std::vector<double>& radii, const Colour& colour) {
  if (static_cast<Eigen::Index>(radii.size()) != sphere.vertices.rows()) {
    throw std::invalid_argument("one radius per sphere vertex");
  }
  Mesh3d mesh = sphere;
  mesh.colour = colour;
  mesh.vertex_colours.clear();
  mesh.smooth = false;
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i) mesh.vertices.row(i) *= radii[i];
  return mesh;
}

Scene3d ams_scene(const AmsFigure& figure) {
  if (!figure.ams || figure.ams->ambient_dimension != 3) {
    throw std::invalid_argument("a 3-D attainable set (torque or force space) to draw");
  }
  const geom::AttainableSet& ams = *figure.ams;
  Scene3d scene;
  scene.title = figure.title;
  scene.axes.names = figure.axis_names;
  scene.axes.unit = figure.unit;
  Eigen::AlignedBox3d box;
  for (Eigen::Index i = 0; i < ams.vertices.cols(); ++i)
    box.extend(Eigen::Vector3d(ams.vertices.col(i)));
  if (figure.nominal) {
    for (Eigen::Index i = 0; i < figure.nominal->vertices.cols(); ++i) {
      box.extend(Eigen::Vector3d(figure.nominal->vertices.col(i)));
    }
  }
  if (figure.sphere_radius) {
    box.extend(Eigen::Vector3d::Constant(*figure.sphere_radius));
    box.extend(Eigen::Vector3d::Constant(-*figure.sphere_radius));
  }
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  if (box.diagonal().norm() == 0.0) {
    box.extend(box.center() + Eigen::Vector3d::Constant(0.1));
    box.extend(box.center() - Eigen::Vector3d::Constant(0.1));
  }
  scene.bounds = box;

  if (figure.sphere_radius) {
    Mesh3d sphere = unit_sphere(5);
    const double r = *figure.sphere_radius;
    sphere.vertices *= r;
    bool any_outside = false;
    for (Eigen::Index i = 0; i < sphere.vertices.rows(); ++i) {
      const bool inside = Inside(ams, sphere.vertices.row(i).transpose());
      any_outside = any_outside || !inside;
      sphere.vertex_colours.push_back(inside ? kSphereInsideColour : kSphereOutsideColour);
    }
    const bool covered = ams.sphere_covered.value_or(!any_outside);
    scene.legend.push_back({"required sphere R = " + geom::format_number(r, 4) + " " + figure.unit +
                                (covered ? " (covered)" : " (NOT covered)"),
                            kSphereInsideColour});
    sphere.name = scene.legend.back().text;
    scene.meshes.push_back(std::move(sphere));
    if (any_outside) scene.legend.push_back({"sphere outside the set", kSphereOutsideColour});
  }
  if (figure.reach) {
    scene.meshes.push_back(*figure.reach);
    scene.meshes.back().name = figure.reach_label;
    scene.legend.push_back({figure.reach_label, figure.reach->colour});
  }
  scene.meshes.push_back(polytope_mesh(ams, kAmsColour));
  scene.meshes.back().name = figure.ams_label;
  scene.legend.push_back({figure.ams_label, kAmsColour});
  scene.lines.push_back(polytope_edges(ams, kAmsEdgeColour, 1.6));
  scene.lines.back().name = figure.ams_label;
  if (figure.nominal) {
    scene.lines.push_back(polytope_edges(*figure.nominal, kNominalEdgeColour, 1.0));
    scene.lines.back().name = figure.nominal_label;
    scene.legend.push_back({figure.nominal_label, kNominalEdgeColour});
  }
  return scene;
}

Scene3d coupling_scene(const CouplingFigure& figure) {
  Scene3d scene;
  scene.title = figure.title;
  scene.axes.names = figure.axis_names;
  scene.axes.unit = "direction";
  scene.bounds =
      Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-1.05), Eigen::Vector3d::Constant(1.05));
  double largest = 0.0;
  bool any_zero = false, any_unreachable = false, any_unknown = false;
  for (double v : figure.values) {
    if (std::isnan(v)) {
      any_unknown = true;
    } else if (std::isinf(v)) {
      any_unreachable = true;
    } else if (v == 0.0) {
      any_zero = true;
    } else {
      largest = std::max(largest, v);
    }
  }
  const Colour zero{0.18, 0.62, 0.45, 1.0}, unreachable{0.25, 0.25, 0.25, 1.0},
      unknown{0.80, 0.80, 0.80, 1.0};
  const std::array<Colour, 4> bins = {Colour{0.95, 0.85, 0.25, 1.0}, Colour{0.96, 0.62, 0.18, 1.0},
                                      Colour{0.90, 0.38, 0.15, 1.0}, Colour{0.80, 0.12, 0.12, 1.0}};
  const auto bin_of = [&](double v) {
    return std::min(3, static_cast<int>(std::ceil(4.0 * v / largest)) - 1);
  };
  Mesh3d sphere = figure.sphere;
  sphere.smooth = true;
  std::array<bool, 4> used{};
  for (double v : figure.values) {
    Colour c = std::isnan(v) ? unknown : std::isinf(v) ? unreachable : v == 0.0 ? zero : Colour{};
    if (std::isfinite(v) && v > 0.0) {
      const int b = std::max(0, bin_of(v));
      c = bins[b];
      used[b] = true;
    }
    sphere.vertex_colours.push_back(c);
  }
  scene.meshes.push_back(std::move(sphere));
  if (any_zero) scene.legend.push_back({"0: no parasitic " + figure.value_unit + " needed", zero});
  for (int b = 0; b < 4; ++b) {
    if (!used[b]) continue;
    scene.legend.push_back({"(" + geom::format_number(largest * b / 4.0, 3) + ", " +
                                geom::format_number(largest * (b + 1) / 4.0, 3) + "] " +
                                figure.value_unit,
                            bins[b]});
  }
  if (any_unreachable) scene.legend.push_back({"not reachable at any cost", unreachable});
  if (any_unknown) scene.legend.push_back({"on the reachable boundary (not computed)", unknown});
  return scene;
}

Scene3d layout_scene(const geom::Layout& layout, const std::string& title) {
  Scene3d scene;
  scene.title = title;
  if (layout.is_geometric()) {
    scene.axes.names = {"x", "y", "z"};
    scene.axes.unit = "m";
    Eigen::AlignedBox3d thrusters;
    for (const geom::Thruster& t : layout.thrusters) thrusters.extend(*t.r_TB_B_m);
    Eigen::AlignedBox3d body;
    if (!layout.body.empty()) {
      Mesh3d mesh;
      mesh.vertices = layout.body.vertices_m;
      mesh.triangles = layout.body.triangles;
      mesh.colour = {0.78, 0.78, 0.80, 0.55};
      for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i)
        body.extend(mesh.vertices.row(i).transpose());
      mesh.name = "body (scene mesh)";
      scene.meshes.push_back(std::move(mesh));
      scene.legend.push_back({scene.meshes.back().name, {0.78, 0.78, 0.80, 1.0}});
    } else {
      body = thrusters;
      const double pad = std::max(0.05, 0.05 * body.diagonal().norm());
      for (int k = 0; k < 3; ++k) {
        if (body.sizes()[k] < 2 * pad) {
          body.min()[k] -= pad;
          body.max()[k] += pad;
        }
      }
      scene.meshes.push_back(Box(body, {0.78, 0.78, 0.80, 0.55}));
      scene.meshes.back().name = "body (box around the thrusters)";
      scene.legend.push_back({scene.meshes.back().name, {0.78, 0.78, 0.80, 1.0}});
    }
    const double size = std::max(body.sizes().maxCoeff(), thrusters.sizes().maxCoeff());
    const double length = 0.35 * std::max(size, 1e-3);
    Eigen::AlignedBox3d all = body.merged(thrusters);
    for (int i = 0; i < layout.size(); ++i) {
      const geom::Thruster& t = layout.thrusters[i];
      const Eigen::Vector3d from = *t.r_TB_B_m, to = from + length * *t.u_T_B;
      scene.meshes.push_back(arrow(from, to, length / 28.0, Palette(i)));
      scene.meshes.back().name = "thruster force direction (id)";
      scene.labels.push_back({to + 0.18 * length * *t.u_T_B, t.id, {0.1, 0.1, 0.1, 1.0}});
      all.extend(to + 0.3 * length * *t.u_T_B);
    }
    Mesh3d com = unit_sphere(2);
    com.vertices *= length / 12.0;
    com.vertices.rowwise() += layout.center_of_mass_m.transpose();
    com.colour = {0.1, 0.1, 0.1, 1.0};
    com.name = "centre of mass";
    scene.meshes.push_back(std::move(com));
    scene.legend.push_back({"thruster force direction (id)", Palette(0)});
    scene.legend.push_back({"centre of mass", {0.1, 0.1, 0.1, 1.0}});
    scene.bounds = all;
    return scene;
  }
  // Matrix form: the torque columns from the origin.
  scene.axes.names = {"bx", "by", "bz"};
  scene.axes.unit = "N·m/N";
  const Eigen::MatrixXd b = geom::effectiveness_matrix(layout, geom::Space::kTorque);
  Eigen::AlignedBox3d all;
  all.extend(Eigen::Vector3d::Zero());
  const double longest = std::max(b.colwise().norm().maxCoeff(), 1e-9);
  // Identical columns (a pair or triple of thrusters with the same torque) draw one arrow with
  // their ids stacked ("1,2,3"), so that no id is printed over another.
  std::vector<bool> drawn(layout.size(), false);
  for (int i = 0; i < layout.size(); ++i) {
    if (drawn[i]) continue;
    std::string ids = layout.thrusters[i].id;
    for (int j = i + 1; j < layout.size(); ++j) {
      if (!drawn[j] && b.col(j) == b.col(i)) {
        ids += "," + layout.thrusters[j].id;
        drawn[j] = true;
      }
    }
    const Eigen::Vector3d to = b.col(i);
    if (to.norm() > 1e-12 * longest) {
      scene.meshes.push_back(arrow(Eigen::Vector3d::Zero(), to, longest / 40.0, Palette(i)));
      scene.meshes.back().name = "torque column b_i of thruster i (id)";
      scene.labels.push_back({to * 1.12, ids, {0.1, 0.1, 0.1, 1.0}});
    } else {
      scene.labels.push_back({Eigen::Vector3d::Zero(), ids + " (zero)", {0.1, 0.1, 0.1, 1.0}});
    }
    all.extend(to * 1.25);
  }
  scene.legend.push_back({"torque column b_i of thruster i (id)", Palette(0)});
  scene.bounds = all;
  return scene;
}

}  // namespace thrustspace::render
