# The git commit the binary is built from, for --version: rewritten at every build, only when it
# changes (cli/version.cmake), so that a rebuild recompiles one small file.
set(THRUSTSPACE_VERSION_CPP "${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp")
add_custom_target(thrustspace_version
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${THRUSTSPACE_VERSION_CPP}
          -DVERSION=${PROJECT_VERSION} -P "${CMAKE_CURRENT_SOURCE_DIR}/version.cmake"
  BYPRODUCTS "${THRUSTSPACE_VERSION_CPP}"
  COMMENT "thrustspace: version and git commit")

add_executable(thrustspace
  alloc.cpp
  ams.cpp
  atomic_file.cpp
  audit.cpp
  shard_file.cpp
  failure_sweep_spread.cpp
  audit_events.cpp
  audit_pure.cpp
  field_flags.cpp
  info.cpp
  convert.cpp
  layout_options.cpp
  mesh_export.cpp
  optimize.cpp
  main.cpp
  output_folder.cpp
  output_guard.cpp
  progress.cpp
  reliability.cpp
  report.cpp
  report_batch.cpp
  robust.cpp
  render.cpp
  simulate.cpp
  simulate_6dof.cpp
  simulation_outputs.cpp
  shared_options.cpp
  present/allocators.cpp
  present/figures.cpp
  present/plots.cpp
  present/pure.cpp
  present/robust.cpp
  "${THRUSTSPACE_VERSION_CPP}"
)
add_dependencies(thrustspace thrustspace_version)

# `audit --mpi`: OpenMPI in a plugin loaded on first use (cli/internal/mpi_runner.h), so that no
# other command loads it. On by default when Debian's libopenmpi-dev is found; never in the
# sanitizer build (OpenMPI's own allocations would be reported as leaks).
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND AND NOT THRUSTSPACE_SANITIZE)
  set(mpi_default ON)
else()
  set(mpi_default OFF)
endif()
option(THRUSTSPACE_MPI "Build the MPI backend of audit --mpi (needs libopenmpi-dev)" ${mpi_default})
if(THRUSTSPACE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(thrustspace_mpi MODULE mpi_plugin.cpp)
  thrustspace_module(thrustspace_mpi)
  set_target_properties(thrustspace_mpi PROPERTIES PREFIX "lib")
  target_link_libraries(thrustspace_mpi PRIVATE MPI::MPI_CXX)
  install(TARGETS thrustspace_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  add_dependencies(thrustspace thrustspace_mpi)
endif()
set(THRUSTSPACE_HAS_MPI ${THRUSTSPACE_MPI} CACHE INTERNAL "audit --mpi built")
set(THRUSTSPACE_MPIEXEC "${MPIEXEC_EXECUTABLE}" CACHE INTERNAL "mpirun for the tests")
# Every command file includes CLI11, nlohmann-json and Eigen: compiled in batches (a unity build),
# their templates are instantiated once per batch instead of once per file. The files whose
# file-local helpers share a name with another's are compiled alone.
set_target_properties(thrustspace PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
set_source_files_properties(info.cpp optimize.cpp simulate_6dof.cpp "${THRUSTSPACE_VERSION_CPP}"
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
thrustspace_module(thrustspace)
thrustspace_pch(thrustspace cli)
thrustspace_needs_plugins(thrustspace)
target_link_libraries(thrustspace PRIVATE thrustspace::geom thrustspace::reliability thrustspace::alloc thrustspace::sim thrustspace::render CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS thrustspace RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
