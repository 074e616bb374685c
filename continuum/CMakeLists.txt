# granflow_continuum: the cross-section momentum balance, its SUNDIALS solvers, and the
# comparison of a prediction with DEM profiles.
add_library(granflow_continuum
  src/bilinear_interpolation.cpp
  src/cross_section_grid.cpp
  src/screened_poisson.cpp
  src/order_field.cpp
  src/order_steady_states.cpp
  src/anderson_acceleration.cpp
  src/nonlocal_flow_rule.cpp
  src/nonlocal_fluidity.cpp
  src/nonlocal_newton.cpp
  src/q6_map.cpp
  src/pressure.cpp
  src/momentum_balance.cpp
  src/kinsol_steady_solver.cpp
  src/cvode_transient_solver.cpp
  src/continuation.cpp
  src/height_from_particle_count.cpp
  src/prediction.cpp
  src/validation.cpp)
target_include_directories(granflow_continuum PUBLIC include)
target_link_libraries(granflow_continuum
  PUBLIC granflow_fitting granflow_io Eigen3::Eigen
  PRIVATE SUNDIALS::kinsol_shared SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared
          SUNDIALS::sunmatrixband_shared SUNDIALS::sunlinsolband_shared SUNDIALS::sunlinsoldense_shared)
