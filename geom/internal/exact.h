#pragma once

// Exact rational arithmetic for geom's decisions. CGAL stays behind this internal header.
#include <CGAL/Gmpq.h>

#include <vector>

#include "geom/effectiveness.h"
#include "geom/internal/exact_double.h"
#include "geom/layout.h"

namespace thrustspace::geom::internal {

using Rational = CGAL::Gmpq;

// A dense rows x cols matrix of rationals, row-major.
struct RationalMatrix {
  int rows = 0;
  int cols = 0;
  std::vector<Rational> entries;

  RationalMatrix(int r, int c) : rows(r), cols(c), entries(static_cast<std::size_t>(r) * c) {}
  Rational& operator()(int r, int c) { return entries[static_cast<std::size_t>(r) * cols + c]; }
  const Rational& operator()(int r, int c) const {
    return entries[static_cast<std::size_t>(r) * cols + c];
  }
};

// The effectiveness matrix computed exactly from the layout's doubles (no rounding at all).
// Throws InputError when the layout has no such space.
RationalMatrix exact_effectiveness(const Layout& layout, Space space);

// Rank by exact Gaussian elimination.
int rank(RationalMatrix matrix);

// The one exact-to-double boundary (geom/internal/exact_double.h), and for CGAL's rationals.
inline double to_double(const Rational& value) { return to_double(value.mpq()); }

}  // namespace thrustspace::geom::internal
