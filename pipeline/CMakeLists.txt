# granflow_pipeline: the workflows over the engines that every front end shares — DEM data to a
# rheology file, validation against the DEM, leave-one-out, the shipped data set.
add_library(granflow_pipeline
  src/rheology_from_data.cpp
  src/validation_run.cpp
  src/order_closure_fit.cpp
  src/nonlocal_amplitude_fit.cpp
  src/prediction_band.cpp
  src/paper_claims.cpp
  src/leave_one_out.cpp
  src/order_steady_state_scan.cpp
  src/shipped_data.cpp)
target_include_directories(granflow_pipeline PUBLIC include)
target_link_libraries(granflow_pipeline PUBLIC granflow_continuum granflow_fitting granflow_io PRIVATE Ceres::ceres)
