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
# NSGA-II (pagmo2, TBB) is a plugin loaded by optimize_layout on first use (geom/plugin.h).
find_package(Pagmo 2.18 REQUIRED)
find_package(TBB REQUIRED)
add_library(thrustspace_nsga2 MODULE internal/nsga2_optimizer.cpp)
thrustspace_module(thrustspace_nsga2)
set_target_properties(thrustspace_nsga2 PROPERTIES PREFIX "lib")
target_link_libraries(thrustspace_nsga2 PRIVATE thrustspace_reliability Pagmo::pagmo TBB::tbb)
install(TARGETS thrustspace_nsga2 LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
