#pragma once

#include "geom/attainable_set.h"

namespace thrustspace::geom::internal {

// The exact attainable set of a generic 3-D layout (torque or force space; no two live columns
// parallel, no three in one plane through the origin) with fixed-width integers and no allocation
// per facet or per vertex. The result is bit for bit the GMP engine's (exact_attainable_set).
// Returns false, leaving `out` alone, for everything else — wrench space, parallel, coplanar or
// rank-deficient columns, more than 64 generators (one machine word of signs), values whose exact
// integers exceed the fixed widths — and the caller then runs the GMP engine. Throws InputError
// like the GMP engine for a failed index out of range. `limbs`, when given, receives 10 P + G of
// the instantiation used (0 when declined).
bool fast_attainable_set(const Layout& layout, const AttainableSetOptions& options,
                         AttainableSet& out, int* limbs = nullptr);

}  // namespace thrustspace::geom::internal
