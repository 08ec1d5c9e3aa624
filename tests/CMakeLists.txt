include(GoogleTest)

# Shared test helpers (temporary folders, file writing) and the compile definitions that let tests
# find the reference layouts and the CLI without guessing relative paths.
add_library(thrustspace_test_support INTERFACE)
target_include_directories(thrustspace_test_support INTERFACE "${PROJECT_SOURCE_DIR}")
target_compile_definitions(thrustspace_test_support INTERFACE
  THRUSTSPACE_LAYOUTS_DIR="${PROJECT_SOURCE_DIR}/layouts")
# Every test may read a scene, draw or optimise: the plugins are built before it (followed through
# this interface library).
thrustspace_needs_plugins(thrustspace_test_support)

# Every file in layouts/ is listed here once; tests/geom/layouts_test.cpp fails when a file in the
# folder is missing from this list, so no layout escapes the CLI run below.
set(THRUSTSPACE_LAYOUT_FILES
  example-bus-geometric.json
  example-bus.gltf
  example-bus.json
  ghobadi2020-config1.json
  ghobadi2020-config2.json
  ghobadi2020-config3.json
  shuttle-rcs-like.json
  spheres.json
)
if(THRUSTSPACE_SANITIZE)
  target_compile_definitions(thrustspace_test_support INTERFACE THRUSTSPACE_SANITIZED)
endif()
string(REPLACE ";" "," THRUSTSPACE_LAYOUT_LIST "${THRUSTSPACE_LAYOUT_FILES}")
target_compile_definitions(thrustspace_test_support INTERFACE
  THRUSTSPACE_LAYOUT_LIST="${THRUSTSPACE_LAYOUT_LIST}")

add_subdirectory(geom)
add_subdirectory(reliability)
add_subdirectory(alloc)
# The figure library's own tests run in the Release suite only: under the sanitizers, figures are
# reached the way hostile input reaches them, through the CLI's render tests (cli_tests).
if(NOT THRUSTSPACE_SANITIZE)
  add_subdirectory(render)
endif()
add_subdirectory(cli)
add_subdirectory(fuzz)
add_subdirectory(property)
add_subdirectory(install)
add_subdirectory(lint)
if(THRUSTSPACE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
