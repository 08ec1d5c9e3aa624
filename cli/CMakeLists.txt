add_executable(thrustspace
  alloc.cpp
  ams.cpp
  atomic_file.cpp
  audit.cpp
  info.cpp
  layout_options.cpp
  main.cpp
  reliability.cpp
)
thrustspace_module(thrustspace)
target_link_libraries(thrustspace PRIVATE thrustspace::geom thrustspace::reliability thrustspace::alloc CLI11::CLI11 nlohmann_json::nlohmann_json)
