#include "cli/present/pure.h"

#include <algorithm>
#include <cstdio>

#include "cli/json_util.h"

namespace thrustspace::cli {

using nlohmann::json;

std::string PureTitle(geom::PureKind kind) {
  return std::string("pure ") + geom::pure_kind_name(kind);
}

const char* PureUnit(geom::PureKind kind) { return kind == geom::PureKind::kTorque ? "N·m" : "N"; }

json PureSetJson(const geom::Layout& layout, const geom::PureSet& set,
                 const std::string& sphere_source, bool with_geometry) {
  json out = {{"pure", geom::pure_kind_name(set.kind)},
              {"failed", Ids(layout, set.failed)},
              {"stuck_on", Ids(layout, set.stuck_on)},
              {"status", geom::pure_status_name(set.status)},
              {"dimension", set.dimension},
              {"wrench_rank", set.wrench_rank},
              {"method", geom::pure_method_name(set.method)},
              {"volume", set.volume},
              {"measure", set.measure},
              {"origin_interior", set.origin_interior},
              {"inscribed_radius", set.inscribed_radius},
              {"sphere_radius", Optional(set.sphere_radius)},
              {"sphere_covered", Optional(set.sphere_covered)},
              {"sphere_source", sphere_source},
              {"facet_count", set.facets},
              {"vertex_count", set.vertices.cols()}};
  if (set.status == geom::PureStatus::kFlat && set.dimension == 2) {
    out["plane_normal"] = Vector(set.plane_normal);
  }
  if (with_geometry) {
    json facets = json::array();
    for (int f = 0; f < set.facets; ++f) {
      facets.push_back(
          {{"normal", Vector(set.facet_normals.col(f))}, {"offset", set.facet_offsets[f]}});
    }
    out["facets"] = facets;
    out["vertices"] = Columns(set.vertices);
  }
  return out;
}

std::string PureSummary(const geom::PureSet& set) {
  const char* unit = PureUnit(set.kind);
  char line[256];
  switch (set.status) {
    case geom::PureStatus::kFull:
      std::snprintf(line, sizeof line, "volume %.6g (%s)^3, inscribed radius %.6g %s%s", set.volume,
                    unit, set.inscribed_radius, unit,
                    set.origin_interior ? "" : " (0 is not inside)");
      break;
    case geom::PureStatus::kFlat: {
      const char* what = set.dimension == 2 ? "area" : set.dimension == 1 ? "length" : "";
      if (set.dimension == 0) {
        std::snprintf(line, sizeof line, "a single point (dimension 0): no %s without %s",
                      set.kind == geom::PureKind::kTorque ? "torque" : "force",
                      set.kind == geom::PureKind::kTorque ? "force" : "torque");
      } else {
        std::snprintf(line, sizeof line, "flat (dimension %d): volume 0, %s %.6g (%s)^%d; no ball",
                      set.dimension, what, set.measure, unit, set.dimension);
      }
      break;
    }
    case geom::PureStatus::kEmpty:
      std::snprintf(line, sizeof line, "empty: no command gives zero %s",
                    set.kind == geom::PureKind::kTorque ? "force" : "torque");
      break;
  }
  return line;
}

geom::AttainableSet PureAsAttainableSet(const geom::PureSet& set) {
  geom::AttainableSet out;
  out.space = set.kind == geom::PureKind::kTorque ? geom::Space::kTorque : geom::Space::kForce;
  out.ambient_dimension = 3;
  out.dimension = std::max(set.dimension, 0);
  out.failed = set.failed;
  out.vertices = set.vertices;
  out.volume = set.volume;
  out.measure = set.measure;
  out.origin_interior = set.origin_interior;
  out.inscribed_radius = set.inscribed_radius;
  out.sphere_radius = set.sphere_radius;
  out.sphere_covered = set.sphere_covered;
  out.facets.reset(3);
  for (int f = 0; f < set.facets; ++f) {
    const Eigen::Vector3d normal = set.facet_normals.col(f);
    out.facets.add(normal.data(), set.facet_offsets[f], {}, {}, {}, set.facet_polygons[f]);
  }
  return out;
}

}  // namespace thrustspace::cli
