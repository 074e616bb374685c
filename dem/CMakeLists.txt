# granflow_dem: the DEM engine of the channel and its measurements. Depends on io only.
add_library(granflow_dem INTERFACE)
target_include_directories(granflow_dem INTERFACE include)
target_link_libraries(granflow_dem INTERFACE granflow_io)
