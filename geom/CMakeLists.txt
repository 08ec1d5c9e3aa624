add_library(thrustspace_geom
  algebraic_feasibility.cpp
  attainable_set.cpp
  covering.cpp
  audit.cpp
  effectiveness.cpp
  event_audit.cpp
  failure_events.cpp
  formats.cpp
  xml_formats.cpp
  input_error.cpp
  internal/exact.cpp
  internal/exact_attainable_set.cpp
  internal/fast_attainable_set.cpp
  internal/gltf_guard.cpp
  internal/integer_zonotope.cpp
  internal/side_tables.cpp
  internal/thruster_values.cpp
  json_reader.cpp
  layout.cpp
  layout_json.cpp
  parallel.cpp
  mesh_file.cpp
  halfspace_volume.cpp
  halfspace_volume_d.cpp
  icosphere.cpp
  plugin.cpp
  polytope_check.cpp
  pure_set.cpp
  redundancy.cpp
  robust.cpp
  dispersion.cpp
  scene.cpp
)
thrustspace_library(thrustspace_geom geom)
target_link_libraries(thrustspace_geom
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL gmpxx gmp mpfr tinyxml2::tinyxml2 ${CMAKE_DL_LIBS})
target_compile_definitions(thrustspace_geom PRIVATE
  "THRUSTSPACE_PLUGIN_DIRS=\"${CMAKE_INSTALL_FULL_LIBDIR}\",\"${CMAKE_LIBRARY_OUTPUT_DIRECTORY}\"")

# Scene files are read by a plugin loaded on first use (geom/internal/scene_plugin.h), so that
# commands on JSON layouts never load assimp.
add_library(thrustspace_assimp MODULE internal/assimp_scene.cpp internal/assimp_export.cpp)
thrustspace_module(thrustspace_assimp)
set_target_properties(thrustspace_assimp PROPERTIES PREFIX "lib")
target_link_libraries(thrustspace_assimp PRIVATE thrustspace_geom assimp::assimp)
install(TARGETS thrustspace_assimp LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
