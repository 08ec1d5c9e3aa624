cmake_minimum_required(VERSION 3.25)
project(thrustspace VERSION 0.1.0 LANGUAGES CXX)

# Build cache: ccache when present (CGAL translation units are slow to compile). The sloppiness
# lets ccache cache the translation units that use a precompiled header.
find_program(THRUSTSPACE_CCACHE ccache)
if(THRUSTSPACE_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CMAKE_COMMAND}" -E env
      "CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime"
      "${THRUSTSPACE_CCACHE}")
endif()
# Precompiled headers: Eigen, nlohmann-json, CLI11 and GoogleTest take 5-10 s each to parse on a
# 2-core CI machine, in every translation unit; one precompiled header per target parses them once.
option(THRUSTSPACE_PCH "Precompile the heavy third-party headers per target" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(THRUSTSPACE_BUILD_TESTS "Build the GoogleTest suites" ON)
# The module libraries are shared by default: an installed package then asks its users for Eigen and
# nlohmann-json only (CGAL, assimp, GLPK, BuDDy, pagmo2, cairo and OSMesa stay private).
option(BUILD_SHARED_LIBS "Build the module libraries as shared libraries" ON)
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

include(GNUInstallDirs)
# Libraries and the OSMesa plugin in one folder of the build tree, as in the install tree, so that
# the renderer finds its plugin beside itself in both (render/README.md).
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/lib")
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Every dependency comes from a Debian package (see README.md).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(tinyxml2 9 REQUIRED)  # SDF and URDF layouts (geom/xml_formats.cpp only)

# One helper sets standard, warnings and include root for every module.
function(thrustspace_module target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 false positives on std::string copies (GCC bugs 105651, 105329): -Wrestrict, and
    # -Warray-bounds / -Wstringop-overflow / -overread inside char_traits once strings are inlined across
    # a shared library's functions.
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-array-bounds -Wno-stringop-overflow
                                              -Wno-stringop-overread)
  endif()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # Calls inside a shared module library may be inlined as in a static one.
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  target_include_directories(${target} PUBLIC "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>")
endfunction()

# One precompiled header per target for what nearly every file includes (STYLE.md 3: none of the
# private dependencies, which stay in their few .cpp files). `kind`: library, cli, test, or
# cli-test (tests that only run the executable: no Eigen).
function(thrustspace_pch target kind)
  if(kind STREQUAL "cli-test")
    # Tests that only run the executable and read its output: nothing in them is worth
    # optimising, and -O0 compiles their GoogleTest and JSON code about 30 % faster than -O1
    # (also under the sanitizers, whose -O1 it follows).
    target_compile_options(${target} PRIVATE -O0)
  elseif(NOT kind STREQUAL "library")
    # The CLI and the tests spend their time in the libraries (built with the build type's -O3):
    # -O1 compiles them in about half the time on the 2-core CI machine.
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
  if(kind MATCHES "test")
    # Test files in batches of four (a unity build): GoogleTest's and JSON's templates are then
    # instantiated once per batch instead of once per file. Helpers a file would share with
    # another live in tests/*_support.h; every other file-local name is unique per target.
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  endif()
  # A precompiled header costs about one translation unit to build: worth it from six on.
  get_target_property(sources ${target} SOURCES)
  list(LENGTH sources source_count)
  if(NOT THRUSTSPACE_PCH OR source_count LESS 6)
    return()
  endif()
  set(headers <algorithm> <cmath> <filesystem> <functional> <map> <memory> <optional> <set>
              <sstream> <stdexcept> <string> <vector> <nlohmann/json.hpp>)
  if(NOT kind STREQUAL "cli-test")
    list(APPEND headers <Eigen/Dense>)
  endif()
  if(kind STREQUAL "cli")
    list(APPEND headers <iostream> <CLI/CLI.hpp>)
  elseif(kind MATCHES "test")
    list(APPEND headers <iostream> <gtest/gtest.h> <gmock/gmock.h>)
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
  if(THRUSTSPACE_CCACHE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -fpch-preprocess)
  endif()
endfunction()

# A module library of the installed package: thrustspace::NAME for find_package(Thrustspace) users.
set(THRUSTSPACE_INSTALLED_MODULES "" CACHE INTERNAL "")
function(thrustspace_library target name)
  thrustspace_module(${target})
  thrustspace_pch(${target} library)
  add_library(thrustspace::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME thrustspace_${name}
                                             VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(${target} INTERFACE
                             "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/thrustspace>")
  set(THRUSTSPACE_INSTALLED_MODULES ${THRUSTSPACE_INSTALLED_MODULES} ${target} CACHE INTERNAL "")
endfunction()

add_subdirectory(geom)
add_subdirectory(reliability)
add_subdirectory(alloc)
add_subdirectory(render)
add_subdirectory(cli)

# The Python module (python/README.md): on by default when pybind11 and Python's headers are found
# (Debian's pybind11-dev, python3-dev); never in the sanitizer build (an instrumented extension
# needs the sanitizer runtime preloaded into the interpreter).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's numpy and pytest are /usr/bin/python3's, not a pyenv's or a virtualenv's.
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
if(pybind11_FOUND AND NOT THRUSTSPACE_SANITIZE)
  set(python_default ON)
else()
  set(python_default OFF)
endif()
option(THRUSTSPACE_PYTHON "Build the Python module thrustspace (needs pybind11-dev, python3-dev)"
       ${python_default})
if(THRUSTSPACE_PYTHON)
  add_subdirectory(python)
endif()

# The installed package: `cmake --install build --prefix P` gives P/bin/thrustspace, the module
# libraries, their public headers (P/include/thrustspace/...) and find_package(Thrustspace) files.
include(CMakePackageConfigHelpers)
install(TARGETS ${THRUSTSPACE_INSTALLED_MODULES} EXPORT ThrustspaceTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(module IN ITEMS geom alloc reliability render)
  install(DIRECTORY ${module}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/thrustspace/${module}
          FILES_MATCHING PATTERN "*.h" PATTERN "internal" EXCLUDE)
endforeach()
set(THRUSTSPACE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Thrustspace)
install(EXPORT ThrustspaceTargets NAMESPACE thrustspace:: DESTINATION ${THRUSTSPACE_CMAKE_DIR})
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/ThrustspaceConfig.cmake @ONLY CONTENT [=[
# find_package(Thrustspace) - targets thrustspace::geom, ::alloc, ::sim, ::reliability, ::render.
# The public headers need Eigen and nlohmann-json only; every other dependency is private to the
# shared libraries.
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
find_dependency(nlohmann_json 3.11)
include("${CMAKE_CURRENT_LIST_DIR}/ThrustspaceTargets.cmake")
]=])
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ThrustspaceConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ThrustspaceConfig.cmake
              ${PROJECT_BINARY_DIR}/ThrustspaceConfigVersion.cmake
        DESTINATION ${THRUSTSPACE_CMAKE_DIR})

if(THRUSTSPACE_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  add_subdirectory(tests)
endif()
