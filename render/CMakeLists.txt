find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# OSMesa is optional: without it the 3-D renderer factory returns null and its tests skip.
option(THRUSTSPACE_WITH_OSMESA "Build the OSMesa 3-D renderer when OSMesa is found" ON)
if(THRUSTSPACE_WITH_OSMESA)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
else()
  set(OSMESA_FOUND FALSE)
endif()

add_library(thrustspace_render
  figures.cpp
  image.cpp
  plot.cpp
  scene3d.cpp
)
add_library(thrustspace::render ALIAS thrustspace_render)
thrustspace_module(thrustspace_render)
target_link_libraries(thrustspace_render PUBLIC thrustspace::geom PRIVATE PkgConfig::CAIRO)
if(OSMESA_FOUND)
  target_sources(thrustspace_render PRIVATE osmesa_renderer.cpp)
  target_compile_definitions(thrustspace_render PRIVATE THRUSTSPACE_HAS_OSMESA)
  target_link_libraries(thrustspace_render PRIVATE PkgConfig::OSMESA)
  message(STATUS "thrustspace: 3-D figures with OSMesa ${OSMESA_VERSION}")
else()
  message(STATUS "thrustspace: no OSMesa - 3-D figures off (install libosmesa6-dev)")
endif()
# Tests and benchmarks ask whether 3-D figures are built.
set(THRUSTSPACE_HAS_OSMESA ${OSMESA_FOUND} CACHE INTERNAL "OSMesa found")
