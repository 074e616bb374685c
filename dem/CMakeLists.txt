# granflow_dem: the DEM engine of the channel and its measurements. Depends on io only.
add_library(granflow_dem
  src/bumpy_base.cpp
  src/checkpoint.cpp
  src/coarse_grain.cpp
  src/flow_history.cpp
  src/contacts.cpp
  src/lammps_deck.cpp
  src/lammps_dump.cpp
  src/lammps_profiles.cpp
  src/lammps_run.cpp
  src/measurement_setup.cpp
  src/neighbour_list.cpp
  src/particle_insertion.cpp
  src/particle_state.cpp
  src/profile_run.cpp
  src/q6.cpp
  src/set_trend.cpp
  src/settling.cpp
  src/simulation_frame.cpp
  src/simulation.cpp
  src/snapshot.cpp
  src/sphere_bin_volume.cpp
  src/steady_state.cpp)
target_include_directories(granflow_dem PUBLIC include)
target_link_libraries(granflow_dem PUBLIC granflow_io OpenMP::OpenMP_CXX)
