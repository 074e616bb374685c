# granflow_fitting: the rheology laws, rheology files and the Ceres fits.
add_library(granflow_fitting
  src/rheology_file.cpp)
target_include_directories(granflow_fitting PUBLIC include)
target_link_libraries(granflow_fitting PUBLIC granflow_io PRIVATE nlohmann_json::nlohmann_json Ceres::ceres)
