add_executable(thrustspace
  alloc.cpp
  ams.cpp
  atomic_file.cpp
  audit.cpp
  figures.cpp
  info.cpp
  layout_options.cpp
  main.cpp
  output_folder.cpp
  plots.cpp
  reliability.cpp
  report.cpp
  render.cpp
  simulate.cpp
)
thrustspace_module(thrustspace)
target_link_libraries(thrustspace PRIVATE thrustspace::geom thrustspace::reliability thrustspace::alloc thrustspace::sim thrustspace::render CLI11::CLI11 nlohmann_json::nlohmann_json)
