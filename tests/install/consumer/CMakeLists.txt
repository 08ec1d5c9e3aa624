# A project that uses an installed Thrustspace the way a user's would: find_package, link, run.
cmake_minimum_required(VERSION 3.25)
project(thrustspace_consumer LANGUAGES CXX)
find_package(Thrustspace 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_compile_features(consumer PRIVATE cxx_std_20)
target_link_libraries(consumer PRIVATE thrustspace::geom)

# Include hygiene of the installed headers: each public header compiles alone, against the install
# tree and what the package's config asks for (Eigen, nlohmann-json) only.
file(GLOB_RECURSE headers RELATIVE "${HEADER_ROOT}" "${HEADER_ROOT}/*.h")
list(LENGTH headers count)
if(count LESS 20)
  message(FATAL_ERROR "only ${count} public headers under ${HEADER_ROOT}")
endif()
set(sources "")
foreach(header IN LISTS headers)
  string(MAKE_C_IDENTIFIER "${header}" stem)
  set(source "${CMAKE_CURRENT_BINARY_DIR}/alone/${stem}.cpp")
  file(WRITE "${source}" "#include \"${header}\"\n#include \"${header}\"  // and #pragma once holds\n")
  list(APPEND sources "${source}")
endforeach()
add_library(header_hygiene OBJECT ${sources})
target_compile_features(header_hygiene PRIVATE cxx_std_20)
target_compile_options(header_hygiene PRIVATE -fsyntax-only -Wall -Wextra -Werror)
target_link_libraries(header_hygiene PRIVATE thrustspace::geom thrustspace::alloc thrustspace::sim
                                             thrustspace::reliability thrustspace::render)
