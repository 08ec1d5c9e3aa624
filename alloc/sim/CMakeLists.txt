add_library(thrustspace_sim
  attitude.cpp
  modulator.cpp
  pd_control.cpp
  propulsion_mass.cpp
  scenario.cpp
  simulation.cpp
)
add_library(thrustspace::sim ALIAS thrustspace_sim)
thrustspace_module(thrustspace_sim)
target_link_libraries(thrustspace_sim PUBLIC thrustspace::alloc)
