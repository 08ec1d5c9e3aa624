cmake_minimum_required(VERSION 3.25)
project(thrustspace VERSION 0.1.0 LANGUAGES CXX)

# Build cache: ccache when present (CGAL translation units are slow to compile).
find_program(THRUSTSPACE_CCACHE ccache)
if(THRUSTSPACE_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${THRUSTSPACE_CCACHE}")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(THRUSTSPACE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(THRUSTSPACE_BUILD_BENCHMARKS "Build the benchmarks in tests/bench" ON)
option(THRUSTSPACE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(THRUSTSPACE_FUZZ "Build the libFuzzer targets (clang; implies the sanitizers)" OFF)

if(THRUSTSPACE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "THRUSTSPACE_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation everywhere; the fuzzer's main is linked into the fuzz targets only.
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(THRUSTSPACE_SANITIZE ON)
endif()
if(THRUSTSPACE_SANITIZE)
  # -O1 (after the build type's -O3, so it wins): sanitizer builds compile about twice as fast
  # and still catch everything; the Release build is the one that is timed.
  add_compile_options(-O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 at -O1 with the sanitizers reports false "may be used uninitialized" inside CGAL's
    # Epic_converter (std::pair<Plane_3, bool>); the Release build keeps the warning on.
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# Every dependency comes from a Debian package (see README.md).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)

# One helper sets standard, warnings and include root for every module.
function(thrustspace_module target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 false positive on std::string assignment (GCC bug 105651).
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  target_include_directories(${target} PUBLIC "${PROJECT_SOURCE_DIR}")
endfunction()

add_subdirectory(geom)
add_subdirectory(reliability)
add_subdirectory(alloc)
add_subdirectory(render)
add_subdirectory(cli)

if(THRUSTSPACE_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  add_subdirectory(tests)
endif()
