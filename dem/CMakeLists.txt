# granflow_dem: the DEM engine of the channel and its measurements. Depends on io only.
add_library(granflow_dem
  src/coarse_grain.cpp
  src/q6.cpp
  src/sphere_bin_volume.cpp
  src/steady_state.cpp)
target_include_directories(granflow_dem PUBLIC include)
target_link_libraries(granflow_dem PUBLIC granflow_io)
