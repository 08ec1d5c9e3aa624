#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geom/attainable_set.h"
#include "geom/layout.h"
#include "render/scene3d.h"

namespace thrustspace::render {

// The toolkit's standard 3-D figures as scenes (paper 1 Figs. 1-9): plain geometry in, a Scene3d
// out, for any Renderer3d.

inline const Colour kAmsColour{0.42, 0.55, 0.80, 0.30};
inline const Colour kAmsEdgeColour{0.12, 0.18, 0.38, 1.0};
inline const Colour kNominalEdgeColour{0.55, 0.55, 0.55, 1.0};
inline const Colour kReachColour{0.96, 0.62, 0.18, 0.45};
inline const Colour kSphereInsideColour{0.18, 0.62, 0.45, 1.0};
inline const Colour kSphereOutsideColour{0.88, 0.18, 0.14, 1.0};

struct AmsFigure {
  std::string title;
  const geom::AttainableSet* ams = nullptr;  // shaded (3-D torque or force sets)
  std::string ams_label = "attainable set";
  const geom::AttainableSet* nominal = nullptr;  // optional: drawn as a wireframe (failures)
  std::string nominal_label = "nominal attainable set (wireframe)";
  std::optional<double> sphere_radius;  // required sphere, coloured by coverage
  std::optional<Mesh3d> reach;          // optional: an allocator's set (radial mesh)
  std::string reach_label;
  std::array<std::string, 3> axis_names{"Mx", "My", "Mz"};
  std::string unit = "N·m";
};

// Throws std::invalid_argument for a set that is not 3-D ambient.
Scene3d ams_scene(const AmsFigure& figure);

// The facets as triangles (polygons fanned), or the polygon of a flat set.
Mesh3d polytope_mesh(const geom::AttainableSet& set, const Colour& colour);
Lines3d polytope_edges(const geom::AttainableSet& set, const Colour& colour, double width_px);

// A star-shaped surface: vertex i of `sphere` (a unit sphere) scaled by radii[i].
Mesh3d radial_mesh(const Mesh3d& sphere, const std::vector<double>& radii, const Colour& colour);

// The coupling figure: the unit sphere of demand directions, each vertex coloured by the least
// parasitic force (or torque) that producing the demand in that direction costs: green where it
// is 0 (the pure set reaches it), yellow to red in four equal bins up to the largest, dark grey
// where nothing reaches that demand, light grey where it was not computed (NaN).
struct CouplingFigure {
  std::string title;
  Mesh3d sphere;               // a unit sphere; its vertices are the directions
  std::vector<double> values;  // one per vertex
  std::string value_unit = "N";
  std::array<std::string, 3> axis_names{"Mx", "My", "Mz"};
};
Scene3d coupling_scene(const CouplingFigure& figure);

// Paper 1 Figs. 1-3: the body (the layout's mesh, or a box around the thrusters) with one arrow per
// thruster along its force, labelled with its id; matrix-form layouts draw their torque columns
// from the origin instead.
Scene3d layout_scene(const geom::Layout& layout, const std::string& title);

}  // namespace thrustspace::render
