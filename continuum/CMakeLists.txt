# granflow_continuum: the cross-section momentum balance and its SUNDIALS solvers.
add_library(granflow_continuum INTERFACE)
target_include_directories(granflow_continuum INTERFACE include)
target_link_libraries(granflow_continuum INTERFACE granflow_fitting granflow_io)
