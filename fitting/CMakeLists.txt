# granflow_fitting: the rheology laws, rheology files, fit data and the Ceres fits.
add_library(granflow_fitting
  src/bin_selection.cpp
  src/csv_data.cpp
  src/fit_data.cpp
  src/friction_measure.cpp
  src/initial_guess.cpp
  src/lateral_stress_ratio.cpp
  src/nonlocal_amplitude.cpp
  src/model_check.cpp
  src/normal_equations_residuals.cpp
  src/order_closure.cpp
  src/parameter_covariance.cpp
  src/pooled_variance.cpp
  src/profile_data.cpp
  src/rheology_file.cpp
  src/rheology_fit.cpp
  src/wall_friction.cpp)
target_include_directories(granflow_fitting PUBLIC include)
target_link_libraries(granflow_fitting PUBLIC granflow_io Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json Ceres::ceres)
