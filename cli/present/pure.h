#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "geom/attainable_set.h"
#include "geom/layout.h"
#include "geom/pure_set.h"

namespace thrustspace::cli {

// A pure-torque or pure-force set (geom/pure_set.h) as JSON, the one shape `ams --pure`,
// `audit --pure` and the report write: status, dimension, method, volume/measure, the ball about
// 0, the sphere's coverage, facets (unit normal, offset) and vertices. `with_geometry` false
// leaves the facet and vertex lists out (counts stay).
nlohmann::json PureSetJson(const geom::Layout& layout, const geom::PureSet& set,
                           const std::string& sphere_source, bool with_geometry = true);

// "pure torque" / "pure force", and the set's unit.
std::string PureTitle(geom::PureKind kind);
const char* PureUnit(geom::PureKind kind);

// One line for text output: "volume 9.938e-05 (N·m)^3, inscribed radius 0.02316 N·m" or
// "flat (dimension 2): area 0.42 (N·m)^2; no ball about 0" or "empty: no command gives zero force".
std::string PureSummary(const geom::PureSet& set);

// The slice as an AttainableSet (its vertices, facets with their polygons, volume, ball), so the
// figures that draw attainable sets draw it exactly.
geom::AttainableSet PureAsAttainableSet(const geom::PureSet& set);

}  // namespace thrustspace::cli
