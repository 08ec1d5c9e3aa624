find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)

add_library(thrustspace_alloc
  allocator.cpp
  attainable.cpp
  box_qp.cpp
  direct.cpp
  enumeration.cpp
  lp.cpp
  pinv.cpp
  qp.cpp
  rpi.cpp
)
add_library(thrustspace::alloc ALIAS thrustspace_alloc)
thrustspace_module(thrustspace_alloc)
target_include_directories(thrustspace_alloc PRIVATE "${GLPK_INCLUDE_DIR}")
target_link_libraries(thrustspace_alloc PUBLIC thrustspace::geom PRIVATE "${GLPK_LIBRARY}")
add_subdirectory(sim)
