#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "geom/effectiveness.h"
#include "geom/layout.h"

namespace thrustspace::geom {

struct AttainableSetOptions {
  Space space = Space::kTorque;
  std::vector<int> failed;                    // thruster indices that produce no thrust
  // [m] wrench space only: force rows are multiplied by this length so that force and torque
  // share the unit N·m; distances (inscribed radius, facet offsets) are in that scaled space.
  double force_scale_m = 1.0;
  std::optional<double> sphere_radius;        // [N·m or N] required sphere to test, > 0
  bool vertices = true;                       // 3-D: compute vertices and facet polygons
};

// One facet of a full-dimensional attainable set: { x : normal . x = offset } ∩ Z.
struct AttainableFacet {
  Eigen::VectorXd normal;       // unit outward normal, ambient dimension
  double offset = 0.0;          // [N·m, N] signed distance of the facet plane from the origin
  std::vector<int> at_max;      // thrusters at max_thrust_N on every point of the facet
  std::vector<int> at_min;      // thrusters at min_thrust_N
  std::vector<int> free;        // thrusters that vary along the facet (columns in its plane)
  std::vector<int> vertices;    // 3-D: polygon, counter-clockwise seen from outside
};

// The exact attainable set Z = { sum_i T_i col_i : min_i <= T_i <= max_i } of a layout minus a
// failure subset, a zonotope built from its generators (parallel columns merged; every decision
// exact). Lengths are in N·m (torque), N (force) or scaled N·m (wrench).
struct AttainableSet {
  Space space = Space::kTorque;
  int ambient_dimension = 3;
  int dimension = 0;             // affine dimension: the rank of the live columns
  int generators = 0;            // distinct column directions after merging
  std::vector<int> failed;
  double force_scale_m = 1.0;    // wrench only
  // 3-D: ambient_dimension x V. For dimension 2 the polygon in order, 1 the two ends, 0 the point.
  Eigen::MatrixXd vertices;
  std::vector<AttainableFacet> facets;  // only when dimension == ambient_dimension
  double volume = 0.0;           // ambient-dimensional volume; 0 when flat
  double measure = 0.0;          // dimension-dimensional measure: volume, area, length (0 for a point)
  bool origin_interior = false;
  double inscribed_radius = 0.0; // largest ball about the origin inside Z; 0 unless interior
  std::optional<double> sphere_radius;
  std::optional<bool> sphere_covered;  // exact: sphere_radius <= inscribed radius
};

// Throws InputError for a space the layout lacks, a non-finite or non-positive force scale, or a
// failed index out of range.
AttainableSet attainable_set(const Layout& layout, const AttainableSetOptions& options = {});

}  // namespace thrustspace::geom
