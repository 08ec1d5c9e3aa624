#pragma once

#include <gmp.h>

namespace thrustspace::geom::internal {

// The one exact-to-double boundary of the toolkit: the nearest double (ties to even) of a GMP
// rational, defined in exact.cpp. This header needs GMP only, so that the files that do not use
// CGAL include it instead of exact.h (which pulls CGAL in) or a declaration of their own.
double to_double(mpq_srcptr value);

}  // namespace thrustspace::geom::internal
