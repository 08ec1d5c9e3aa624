add_library(thrustspace_geom
  algebraic_feasibility.cpp
  attainable_set.cpp
  audit.cpp
  effectiveness.cpp
  input_error.cpp
  internal/exact.cpp
  internal/fast_attainable_set.cpp
  internal/gltf_guard.cpp
  internal/integer_zonotope.cpp
  internal/thruster_values.cpp
  json_reader.cpp
  layout.cpp
  layout_json.cpp
  halfspace_volume.cpp
  polytope_check.cpp
  redundancy.cpp
  scene.cpp
)
thrustspace_library(thrustspace_geom geom)
target_link_libraries(thrustspace_geom
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL assimp::assimp gmpxx gmp mpfr)
