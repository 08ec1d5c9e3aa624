#pragma once

#include <optional>
#include <string>

#include "geom/attainable_set.h"
#include "geom/halfspace_volume.h"
#include "geom/layout.h"

namespace thrustspace::geom {

// Independent checks of an attainable set, each exact:
//  - closed form: sum over D-subsets of thrusters of |det| * prod (max - min) equals the volume;
//  - CGAL (3-D): the facet polygons form a closed Surface_mesh whose CGAL volume (on exact
//    Epeck points) equals the volume, with every polygon planar and convex;
//  - hull (3-D, at most `max_hull_thrusters` live thrusters): CGAL's convex hull of all 2^n
//    corner images has exactly the same vertex set (2-D hull for a flat set, ends for a segment).
struct PolytopeCheck {
  bool closed_form_matches = false;
  std::optional<bool> mesh_closed;           // 3-D full-dimensional only
  std::optional<bool> mesh_volume_matches;   // 3-D full-dimensional only
  std::optional<bool> facets_planar_convex;  // 3-D full-dimensional only
  std::optional<bool> hull_matches;          // 3-D with few enough live thrusters
  int hull_vertices = 0;
  std::string message;  // what differed, empty when all passed

  bool ok() const { return message.empty(); }
};

// The baseline that the zonotope construction replaces: CGAL's convex hull of all 2^n corner
// images sum_i T_i col_i, T_i in {min_i, max_i}, of the live torque or force columns. With
// `exact`, the corner images are exact rationals and the hull uses CGAL's exact kernel (the same
// exact polytope as attainable_set); without, double coordinates with exact predicates (faster,
// but the hull of rounded points). Returns the number of hull vertices. For benchmarks; n <= 24.
int corner_hull_vertex_count(const Layout& layout, const AttainableSetOptions& options, bool exact);

PolytopeCheck check_attainable_set(const Layout& layout, const AttainableSetOptions& options,
                                   int max_hull_thrusters = 14);

// The fixed-width fast path of attainable_set against the GMP engine on one layout.
struct FastPathCheck {
  bool taken = false;      // the fast path built the set (it declines degenerate or too-wide input)
  int limbs = 0;           // 10 P + G of the instantiation that built it (12, 22, 23, 24), else 0
  bool identical = false;  // every field of both results is the same, bit for bit
  std::string difference;  // the first field that differs
};
FastPathCheck check_fast_attainable_set(const Layout& layout, const AttainableSetOptions& options);

// The attainable set by the GMP engine alone (what attainable_set gives when the fast path
// declines), for benchmarks and cross-checks.
AttainableSet gmp_attainable_set(const Layout& layout, const AttainableSetOptions& options);

}  // namespace thrustspace::geom
