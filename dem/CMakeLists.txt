# granflow_dem: the DEM of the channel, four libraries with one-way dependencies (on io below them):
#   engine       the native simulation: particles, contacts, neighbour list, base, settling, checkpoint
#   measurement  what is measured on frames of a flow, whichever engine made them
#   run          the run schedule over an engine interface, and the native engine that implements it
#   lammps       the same scene through LAMMPS: deck, dumps, and the engine of staged lmp runs
# All public headers are granflow/dem/x.hpp.

# granflow_dem_NAME from NAME/src/SOURCES, its public headers in NAME/include.
function(granflow_dem_library name)
  cmake_parse_arguments(L "" "" "SOURCES;LINKS" ${ARGN})
  list(TRANSFORM L_SOURCES PREPEND ${name}/src/)
  add_library(granflow_dem_${name} ${L_SOURCES})
  target_include_directories(granflow_dem_${name} PUBLIC ${name}/include)
  target_link_libraries(granflow_dem_${name} PUBLIC ${L_LINKS})
endfunction()

granflow_dem_library(engine
  SOURCES bumpy_base.cpp checkpoint.cpp contacts.cpp neighbour_list.cpp particle_insertion.cpp particle_state.cpp
          settling.cpp simulation.cpp snapshot.cpp team_wait.cpp
  LINKS granflow_io OpenMP::OpenMP_CXX)
# The engine reads no errno: without it, sqrt is one instruction with no branch to the library
# for a negative argument, and √kn of the contact law is computed once, not once per contact.
target_compile_options(granflow_dem_engine PRIVATE -fno-math-errno)
granflow_dem_library(measurement
  SOURCES coarse_grain.cpp crystalline_order.cpp flow_history.cpp measurement_setup.cpp q6.cpp set_trend.cpp
          sphere_bin_volume.cpp steady_state.cpp
  LINKS granflow_io)
granflow_dem_library(run
  SOURCES chosen_sets.cpp native_engine.cpp profile_run.cpp run_schedule.cpp run_state.cpp simulation_frame.cpp
  LINKS granflow_dem_engine granflow_dem_measurement)
granflow_dem_library(lammps
  SOURCES lammps_deck.cpp lammps_dump.cpp lammps_engine.cpp lammps_profiles.cpp lammps_run.cpp lammps_stages.cpp
          order_remeasurement.cpp
  LINKS granflow_dem_run granflow_dem_engine granflow_dem_measurement)

add_library(granflow_dem INTERFACE)
target_link_libraries(granflow_dem INTERFACE granflow_dem_engine granflow_dem_measurement granflow_dem_run
                      granflow_dem_lammps)
