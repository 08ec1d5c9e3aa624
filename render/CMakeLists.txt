find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(thrustspace_render
  plot.cpp
)
add_library(thrustspace::render ALIAS thrustspace_render)
thrustspace_module(thrustspace_render)
target_link_libraries(thrustspace_render PRIVATE PkgConfig::CAIRO)
