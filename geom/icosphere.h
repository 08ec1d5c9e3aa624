#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace thrustspace::geom {

// The icosahedron on the unit sphere, each triangle split `subdivisions` times into four with the
// midpoints pushed out to the sphere (0..6: 12, 42, 162, 642, 2562, 10242, 40962 vertices).
// Used to draw spheres (render) and as a net of demands on a sphere (alloc). Throws
// std::invalid_argument outside 0..6.
struct Icosphere {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
};
Icosphere icosphere(int subdivisions);

}  // namespace thrustspace::geom
