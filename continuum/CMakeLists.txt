# granflow_continuum: the cross-section momentum balance, its SUNDIALS solvers, and the
# comparison of a prediction with DEM profiles.
add_library(granflow_continuum
  src/validation.cpp)
target_include_directories(granflow_continuum PUBLIC include)
target_link_libraries(granflow_continuum PUBLIC granflow_fitting granflow_io)
