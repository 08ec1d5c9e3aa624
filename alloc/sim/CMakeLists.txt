add_library(thrustspace_sim
  attitude.cpp
  baseline_sweep.cpp
  dp_policy.cpp
  failure_sweep.cpp
  internal/failed_thrusters.cpp
  modulator.cpp
  pd_control.cpp
  propulsion_mass.cpp
  relative_orbit.cpp
  scenario.cpp
  simulation.cpp
  lyapunov.cpp
  six_dof.cpp
  six_dof_scenario.cpp
)
thrustspace_library(thrustspace_sim sim)
target_link_libraries(thrustspace_sim PUBLIC thrustspace::alloc)
