# The granflow command: one file per subcommand.
add_executable(granflow
  main.cpp
  average_command.cpp
  figures.cpp
  gnuplot_figure.cpp
  dem_command.cpp
  demo_command.cpp
  demo_report.cpp
  fit_command.cpp
  plot_command.cpp
  predict_command.cpp
  profiles_command.cpp
  remeasure_command.cpp
  status_command.cpp
  validate_command.cpp
  validation_table.cpp)
target_link_libraries(granflow PRIVATE granflow_pipeline granflow_dem granflow_fitting granflow_continuum granflow_io CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(granflow PRIVATE GRANFLOW_SOURCE_DATA="${CMAKE_SOURCE_DIR}/data")
