include(GoogleTest)

# Shared test helpers (temporary folders, file writing) and the compile definitions that let tests
# find the reference layouts and the CLI without guessing relative paths.
add_library(thrustspace_test_support INTERFACE)
target_include_directories(thrustspace_test_support INTERFACE "${PROJECT_SOURCE_DIR}")
target_compile_definitions(thrustspace_test_support INTERFACE
  THRUSTSPACE_LAYOUTS_DIR="${PROJECT_SOURCE_DIR}/layouts"
  THRUSTSPACE_FORMATS_DIR="${PROJECT_SOURCE_DIR}/tests/data/formats")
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

# The Python module's pytest suite (python/tests): the bindings against the CLI's --json on the
# shipped layouts, the install into the site path, and the examples run on small inputs.
if(TARGET thrustspace_python)
  add_test(NAME python.pytest
    COMMAND "${THRUSTSPACE_PYTHON_EXECUTABLE}" -m pytest -q -p no:cacheprovider
            "${PROJECT_SOURCE_DIR}/python/tests"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  # The vectorised-allocation benchmark once, briefly, as a smoke (BENCHMARKS.md has the real run).
  add_test(NAME bench.python_allocate_smoke
    COMMAND "${THRUSTSPACE_PYTHON_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/tests/bench/python_allocate_bench.py"
            --demands 1000 --repeat 1
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(bench.python_allocate_smoke PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
  set_tests_properties(python.pytest PROPERTIES LABELS "python" TIMEOUT 900 COST 120
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;THRUSTSPACE_CLI=$<TARGET_FILE:thrustspace>;THRUSTSPACE_BUILD_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
add_subdirectory(lint)
if(THRUSTSPACE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
