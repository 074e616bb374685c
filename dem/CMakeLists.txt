# granflow_dem: the DEM of the channel, four libraries with one-way dependencies (on io below them):
#   engine       the native simulation: particles, contacts, neighbour list, base, settling, checkpoint
#   measurement  what is measured on frames of a flow, whichever engine made them
#   run          the run schedule over an engine interface, and the native engine that implements it
#   lammps       the same scene through LAMMPS: deck, dumps, and the engine of staged lmp runs
# All public headers are granflow/dem/x.hpp.
add_library(granflow_dem_engine
  engine/src/bumpy_base.cpp
  engine/src/checkpoint.cpp
  engine/src/contacts.cpp
  engine/src/neighbour_list.cpp
  engine/src/particle_insertion.cpp
  engine/src/particle_state.cpp
  engine/src/settling.cpp
  engine/src/simulation.cpp
  engine/src/snapshot.cpp)
target_include_directories(granflow_dem_engine PUBLIC engine/include)
target_link_libraries(granflow_dem_engine PUBLIC granflow_io OpenMP::OpenMP_CXX)

add_library(granflow_dem_measurement
  measurement/src/coarse_grain.cpp
  measurement/src/flow_history.cpp
  measurement/src/measurement_setup.cpp
  measurement/src/q6.cpp
  measurement/src/set_trend.cpp
  measurement/src/sphere_bin_volume.cpp
  measurement/src/steady_state.cpp)
target_include_directories(granflow_dem_measurement PUBLIC measurement/include)
target_link_libraries(granflow_dem_measurement PUBLIC granflow_io)

add_library(granflow_dem_run
  run/src/native_engine.cpp
  run/src/profile_run.cpp
  run/src/run_schedule.cpp
  run/src/run_state.cpp
  run/src/simulation_frame.cpp)
target_include_directories(granflow_dem_run PUBLIC run/include)
target_link_libraries(granflow_dem_run PUBLIC granflow_dem_engine granflow_dem_measurement)

add_library(granflow_dem_lammps
  lammps/src/lammps_deck.cpp
  lammps/src/lammps_dump.cpp
  lammps/src/lammps_engine.cpp
  lammps/src/lammps_profiles.cpp
  lammps/src/lammps_run.cpp
  lammps/src/lammps_stages.cpp)
target_include_directories(granflow_dem_lammps PUBLIC lammps/include)
target_link_libraries(granflow_dem_lammps PUBLIC granflow_dem_run granflow_dem_engine granflow_dem_measurement)

add_library(granflow_dem INTERFACE)
target_link_libraries(granflow_dem INTERFACE granflow_dem_engine granflow_dem_measurement granflow_dem_run
                      granflow_dem_lammps)
