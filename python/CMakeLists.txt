# The Python module `thrustspace` (python/README.md): pybind11 bindings of the libraries, built
# into build/python/thrustspace/ (importable with PYTHONPATH=build/python) and installed by
# `cmake --install` into the Python site path under the prefix.
# The interpreter is chosen in the top-level CMakeLists.txt (Debian's /usr/bin/python3 first).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(package_dir "${PROJECT_BINARY_DIR}/python/thrustspace")
pybind11_add_module(thrustspace_python MODULE NO_EXTRAS
  src/module.cpp
  src/layout.cpp
  src/geometry.cpp
  src/allocation.cpp
  src/simulation.cpp
)
thrustspace_module(thrustspace_python)
target_compile_definitions(thrustspace_python PRIVATE THRUSTSPACE_VERSION="${PROJECT_VERSION}")
target_link_libraries(thrustspace_python PRIVATE thrustspace::geom thrustspace::alloc
                      thrustspace::sim thrustspace::reliability thrustspace::render)
set_target_properties(thrustspace_python PROPERTIES
  OUTPUT_NAME _thrustspace
  CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY "${package_dir}")
thrustspace_needs_plugins(thrustspace_python)

# The pure-Python part of the package beside the extension, so that the build tree imports as the
# install tree does.
set(package_files __init__.py __init__.pyi _thrustspace.pyi py.typed)
set(copied "")
foreach(file IN LISTS package_files)
  add_custom_command(OUTPUT "${package_dir}/${file}"
    COMMAND "${CMAKE_COMMAND}" -E copy "${CMAKE_CURRENT_SOURCE_DIR}/thrustspace/${file}" "${package_dir}/${file}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/thrustspace/${file}" VERBATIM)
  list(APPEND copied "${package_dir}/${file}")
endforeach()
add_custom_target(thrustspace_python_files ALL DEPENDS ${copied})
add_dependencies(thrustspace_python thrustspace_python_files)

# Install: into the site path under the prefix, as Debian lays it out (lib/python3/dist-packages for
# /usr/bin/python3), with an rpath from there to the libraries.
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c
          "import sys, sysconfig, os; p = sysconfig.get_path('platlib'); b = sysconfig.get_config_var('platbase') or sys.prefix; print(os.path.relpath(p, b))"
  OUTPUT_VARIABLE site_relative OUTPUT_STRIP_TRAILING_WHITESPACE)
# Debian's interpreter reports /usr/local/lib/python3.X/dist-packages against a base of /usr: under
# the prefix that is lib/python3.X/dist-packages (in its path for the default prefix /usr/local).
string(REGEX REPLACE "^local/" "" site_relative "${site_relative}")
set(THRUSTSPACE_PYTHON_INSTALL_DIR "${site_relative}" CACHE STRING
    "Where `cmake --install` puts the Python package, relative to the prefix")
file(RELATIVE_PATH to_libraries "/prefix/${THRUSTSPACE_PYTHON_INSTALL_DIR}/thrustspace"
     "/prefix/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(thrustspace_python PROPERTIES INSTALL_RPATH "$ORIGIN/${to_libraries}")
install(TARGETS thrustspace_python LIBRARY DESTINATION "${THRUSTSPACE_PYTHON_INSTALL_DIR}/thrustspace")
list(TRANSFORM package_files PREPEND thrustspace/)
install(FILES ${package_files} DESTINATION "${THRUSTSPACE_PYTHON_INSTALL_DIR}/thrustspace")
set(THRUSTSPACE_PYTHON_EXECUTABLE "${Python_EXECUTABLE}" CACHE INTERNAL "The module's interpreter")
