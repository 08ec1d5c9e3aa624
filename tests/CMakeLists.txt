include(GoogleTest)
add_subdirectory(geom)
add_subdirectory(cli)
