# ctest: installs the build tree into a fresh prefix, builds tests/install/consumer against it with
# find_package(Thrustspace) (each public header also compiled alone), runs the consumer on a layout
# and the installed CLI, and checks both print the same AMS volume as the build tree's CLI.
# Inputs: BUILD_DIR, SOURCE_DIR, WORK_DIR, LAYOUT, GENERATOR.
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run("${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(file IN ITEMS bin/thrustspace lib/cmake/Thrustspace/ThrustspaceConfig.cmake
                      lib/cmake/Thrustspace/ThrustspaceConfigVersion.cmake
                      include/thrustspace/geom/layout.h include/thrustspace/alloc/allocator.h
                      include/thrustspace/alloc/sim/simulation.h
                      include/thrustspace/reliability/layout_reliability.h
                      include/thrustspace/render/plot.h)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "the install tree has no ${file}")
  endif()
endforeach()
file(GLOB_RECURSE internal "${prefix}/include/*/internal/*")
if(internal)
  message(FATAL_ERROR "internal headers were installed: ${internal}")
endif()
# No public header names a private dependency (STYLE.md 19).
file(GLOB_RECURSE headers "${prefix}/include/thrustspace/*.h")
foreach(header IN LISTS headers)
  file(STRINGS "${header}" includes REGEX "^#include")
  foreach(line IN LISTS includes)
    if(line MATCHES "[<\"](CGAL|assimp|GL|glpk|bdd|cairo|gmp|gmpxx|mpfr|pagmo|tbb|osmesa)[/.>\"]")
      message(FATAL_ERROR "${header}: a public header includes a private dependency: ${line}")
    endif()
  endforeach()
endforeach()

run("${CMAKE_COMMAND}" -S "${SOURCE_DIR}/tests/install/consumer" -B "${WORK_DIR}/consumer"
    -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}"
    "-DHEADER_ROOT=${prefix}/include/thrustspace")
run("${CMAKE_COMMAND}" --build "${WORK_DIR}/consumer")
run("${WORK_DIR}/consumer/consumer" "${LAYOUT}")
set(consumer "${out}")
message(STATUS "consumer: ${consumer}")
if(NOT consumer MATCHES "AMS volume ([0-9.e+-]+)")
  message(FATAL_ERROR "the consumer printed no volume: ${consumer}")
endif()
set(consumer_volume "${CMAKE_MATCH_1}")

# The installed CLI runs from the install tree (its libraries found through its RPATH), with the
# same answer as the consumer.
run("${prefix}/bin/thrustspace" ams "${LAYOUT}" --json)
string(JSON cli_volume GET "${out}" volume)
run("${prefix}/bin/thrustspace" --version)
message(STATUS "installed: ${out}")
# Both as numbers printed with 10 significant digits.
execute_process(COMMAND printf "%.10g" "${cli_volume}" OUTPUT_VARIABLE cli_rounded)
if(NOT cli_rounded STREQUAL consumer_volume)
  message(FATAL_ERROR "consumer volume ${consumer_volume} != installed CLI volume ${cli_volume}")
endif()
message(STATUS "install test: consumer and installed CLI agree on the volume ${consumer_volume}")
