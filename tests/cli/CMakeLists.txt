# Two executables: cli_tests exercises what a hostile input reaches (loaders, geometry, audit,
# allocators, figures, the bad-input catalogue) and runs in the sanitizer build too; cli_long_tests
# flies the closed-loop simulations and builds the report and the optimiser's front, in the Release
# suite only (label "long").
function(thrustspace_cli_tests target)
  add_executable(${target} ${ARGN})
  thrustspace_module(${target})
  thrustspace_pch(${target} cli-test)
  # thrustspace::render: figures the CLI writes are decoded and checked for what a reader sees.
  target_link_libraries(${target} PRIVATE thrustspace_test_support nlohmann_json::nlohmann_json
    thrustspace::render GTest::gmock GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE THRUSTSPACE_CLI="$<TARGET_FILE:thrustspace>"
    THRUSTSPACE_FUZZ_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz"
    THRUSTSPACE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/alloc/sim/scenarios"
    THRUSTSPACE_TEST_POLICY_CACHE="${CMAKE_BINARY_DIR}/policy-cache"
    THRUSTSPACE_SCREENSHOT_DIR="${CMAKE_BINARY_DIR}/screenshots")
  add_dependencies(${target} thrustspace)
  if(THRUSTSPACE_HAS_MPI AND THRUSTSPACE_MPIEXEC)
    target_compile_definitions(${target} PRIVATE THRUSTSPACE_MPIEXEC="${THRUSTSPACE_MPIEXEC}")
  endif()
  if(THRUSTSPACE_HAS_OSMESA)
    target_compile_definitions(${target} PRIVATE THRUSTSPACE_HAS_OSMESA)
  endif()
  # The report's HTML is checked in headless Chromium when the machine has it (Debian `chromium`).
  find_program(THRUSTSPACE_CHROMIUM NAMES chromium chromium-browser)
  if(THRUSTSPACE_CHROMIUM)
    target_compile_definitions(${target} PRIVATE THRUSTSPACE_CHROMIUM="${THRUSTSPACE_CHROMIUM}")
  endif()
endfunction()

thrustspace_cli_tests(cli_tests
  alloc_test.cpp
  ams_test.cpp
  audit_test.cpp
  bad_input_test.cpp
  contract_test.cpp
  determinism_test.cpp
  info_test.cpp
  convert_test.cpp
  shard_test.cpp
  mpi_test.cpp
  reliability_test.cpp
  render_test.cpp
  robustness_test.cpp
  robust_test.cpp
)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)
if(NOT THRUSTSPACE_SANITIZE)
  thrustspace_cli_tests(cli_long_tests
    optimize_test.cpp
    report_test.cpp
    simulate_test.cpp
    simulate_6dof_test.cpp
  )
  gtest_discover_tests(cli_long_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long COST 100)
endif()

# Every reference layout runs through the CLI, human-readable and --json.
foreach(layout IN LISTS THRUSTSPACE_LAYOUT_FILES)
  add_test(NAME layout.info.${layout}
    COMMAND thrustspace info "${PROJECT_SOURCE_DIR}/layouts/${layout}")
  add_test(NAME layout.info_json.${layout}
    COMMAND thrustspace info "${PROJECT_SOURCE_DIR}/layouts/${layout}" --json)
  add_test(NAME layout.ams_verify.${layout}
    COMMAND thrustspace ams "${PROJECT_SOURCE_DIR}/layouts/${layout}" --verify)
  add_test(NAME layout.audit_verify.${layout}
    COMMAND thrustspace audit "${PROJECT_SOURCE_DIR}/layouts/${layout}" --verify --verify-sample 200)
  add_test(NAME layout.redundancy.${layout}
    COMMAND thrustspace redundancy "${PROJECT_SOURCE_DIR}/layouts/${layout}")
endforeach()

# Reliability for every reference layout that carries failure rates and a mission duration.
foreach(layout IN ITEMS ghobadi2020-config1.json ghobadi2020-config2.json
                       ghobadi2020-config3.json example-bus.json example-bus-geometric.json
                       shuttle-rcs-like.json)
  add_test(NAME layout.reliability.${layout}
    COMMAND thrustspace reliability "${PROJECT_SOURCE_DIR}/layouts/${layout}" --json)
endforeach()

# The closed-loop manoeuvre for every reference layout with a spacecraft inertia (paper 1's three).
foreach(layout IN ITEMS ghobadi2020-config1.json ghobadi2020-config2.json ghobadi2020-config3.json)
  add_test(NAME layout.simulate.${layout}
    COMMAND thrustspace simulate "${PROJECT_SOURCE_DIR}/layouts/${layout}" --strict
            --out "${CMAKE_CURRENT_BINARY_DIR}/simulate-${layout}")
  set_tests_properties(layout.simulate.${layout} PROPERTIES LABELS long)
endforeach()
