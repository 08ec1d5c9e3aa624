find_path(BUDDY_INCLUDE_DIR bdd.h REQUIRED)
find_library(BUDDY_LIBRARY bdd REQUIRED)

add_library(thrustspace_reliability
  cut_set_bdd.cpp
  layout_optimizer.cpp
  layout_reliability.cpp
  mission_sizing.cpp
)
thrustspace_library(thrustspace_reliability reliability)
target_include_directories(thrustspace_reliability PRIVATE "${BUDDY_INCLUDE_DIR}")
target_link_libraries(thrustspace_reliability PUBLIC thrustspace::geom PRIVATE "${BUDDY_LIBRARY}")
find_package(Pagmo 2.18 REQUIRED)
find_package(TBB REQUIRED)
target_link_libraries(thrustspace_reliability PRIVATE Pagmo::pagmo TBB::tbb)
