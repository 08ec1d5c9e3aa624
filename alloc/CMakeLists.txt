find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)

add_library(thrustspace_alloc
  allocator.cpp
  attainable.cpp
  box_qp.cpp
  compare.cpp
  direct.cpp
  enumeration.cpp
  lp.cpp
  pinv.cpp
  qp.cpp
  rpi.cpp
)
thrustspace_library(thrustspace_alloc alloc)
target_include_directories(thrustspace_alloc PRIVATE "${GLPK_INCLUDE_DIR}")
target_link_libraries(thrustspace_alloc PUBLIC thrustspace::geom PRIVATE "${GLPK_LIBRARY}")
add_subdirectory(sim)
