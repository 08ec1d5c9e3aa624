find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# OSMesa is optional: without it the 3-D renderer factory returns null and its tests skip.
option(THRUSTSPACE_WITH_OSMESA "Build the OSMesa 3-D renderer when OSMesa is found" ON)
if(THRUSTSPACE_WITH_OSMESA)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
else()
  set(OSMESA_FOUND FALSE)
endif()

# The report's interactive viewer: viewer/viewer.js is compiled in; three.js is read at run time
# from Debian's libjs-three (a missing package is said in the report, not a build failure).
# viewer_js.cpp is written when CMake configures (and again whenever viewer.js changes): a build-time
# custom command would make every render object wait for the libraries render links (CMake orders
# a target's compilations after its dependencies when it has generated sources).
set(THRUSTSPACE_VIEWER_JS_CPP "${CMAKE_CURRENT_BINARY_DIR}/viewer_js.cpp")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS viewer/viewer.js embed_text.cmake)
set(INPUT "${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js")
set(OUT "${THRUSTSPACE_VIEWER_JS_CPP}")
set(NAME kViewerScript)
set(NAMESPACE thrustspace::render)
include(embed_text.cmake)
unset(INPUT)
unset(OUT)
unset(NAME)
unset(NAMESPACE)
find_path(THRUSTSPACE_THREE_JS_DIR three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
if(NOT THRUSTSPACE_THREE_JS_DIR)
  message(STATUS "thrustspace: no three.js (libjs-three): the report's 3-D viewers will say so")
  set(THRUSTSPACE_THREE_JS_DIR /usr/share/javascript/three)
endif()

add_library(thrustspace_render
  figures.cpp
  image.cpp
  plot.cpp
  scene3d.cpp
  web_viewer.cpp
  "${THRUSTSPACE_VIEWER_JS_CPP}"
)
thrustspace_library(thrustspace_render render)
target_link_libraries(thrustspace_render PUBLIC thrustspace::geom PRIVATE PkgConfig::CAIRO)
set_source_files_properties(web_viewer.cpp PROPERTIES
  COMPILE_DEFINITIONS "THRUSTSPACE_THREE_JS_DIR=\"${THRUSTSPACE_THREE_JS_DIR}\"")
if(OSMESA_FOUND)
  # A plugin loaded on the first 3-D figure (render/internal/osmesa_renderer.h), so that OSMesa and
  # the LLVM behind it are loaded only by the commands that draw in 3-D.
  add_library(thrustspace_osmesa MODULE osmesa_renderer.cpp)
  thrustspace_module(thrustspace_osmesa)
  set_target_properties(thrustspace_osmesa PROPERTIES PREFIX "lib")
  target_link_libraries(thrustspace_osmesa PRIVATE thrustspace_render PkgConfig::OSMESA PkgConfig::CAIRO)
  target_compile_definitions(thrustspace_render PRIVATE THRUSTSPACE_HAS_OSMESA)
  install(TARGETS thrustspace_osmesa LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  message(STATUS "thrustspace: 3-D figures with OSMesa ${OSMESA_VERSION}")
else()
  message(STATUS "thrustspace: no OSMesa - 3-D figures off (install libosmesa6-dev)")
endif()
# Whatever may read a scene, draw in 3-D or optimise builds the plugins with it (a plugin links the
# library that loads it, so that library itself cannot depend on it).
function(thrustspace_needs_plugins target)
  foreach(plugin IN ITEMS thrustspace_osmesa thrustspace_nsga2 thrustspace_assimp thrustspace_mpi)
    if(TARGET ${plugin})
      add_dependencies(${target} ${plugin})
    endif()
  endforeach()
endfunction()
# Tests and benchmarks ask whether 3-D figures are built.
set(THRUSTSPACE_HAS_OSMESA ${OSMESA_FOUND} CACHE INTERNAL "OSMesa found")
