#pragma once

// The exact form of an attainable set, for tests and cross-checks (CGAL, closed form, hull).
#include <gmpxx.h>

#include <vector>

#include "geom/attainable_set.h"
#include "geom/internal/integer_zonotope.h"

namespace thrustspace::geom::internal {

struct ExactFacet {
  IntegerVector normal;  // outward, integer
  // The facet plane is normal . x = support / (2 * scale); support > 0 iff the origin is strictly
  // inside this facet's half-space.
  Integer support;
  std::vector<int> vertices;            // indices into ExactAttainableSet::vertices (3-D)
  std::vector<signed char> class_sign;  // sign of normal . p_c for every class
};

struct ExactAttainableSet {
  RationalMatrix columns{0, 0};  // the live layout's columns (after force scaling)
  IntegerZonotope zonotope;
  int dimension = 0;
  std::vector<IntegerVector> vertices;  // x = vertex / zonotope.scale
  std::vector<ExactFacet> facets;
  mpq_class volume;
  bool origin_interior = false;
  mpq_class inscribed_radius_squared;  // 0 unless the origin is interior
  AttainableSet result;                // the same, converted to double once
};

ExactAttainableSet exact_attainable_set(const Layout& layout, const AttainableSetOptions& options);

// Throws InputError for options no attainable set takes (the checks both engines share).
void check_attainable_set_options(const AttainableSetOptions& options);

// The nearest double (ties to even) of a rational.
inline double to_double(const mpq_class& q) { return to_double(q.get_mpq_t()); }

}  // namespace thrustspace::geom::internal
