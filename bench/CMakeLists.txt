# Benchmarks print tables (Google Benchmark or a bench program); `make bench` builds them.
add_custom_target(benchmarks)

add_executable(coarse_grain_bench coarse_grain_bench.cpp)
target_link_libraries(coarse_grain_bench PRIVATE granflow_dem benchmark::benchmark)
add_dependencies(benchmarks coarse_grain_bench)

add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE granflow_dem)
add_dependencies(benchmarks dem_bench)

add_executable(fit_bench fit_bench.cpp)
target_link_libraries(fit_bench PRIVATE granflow_fitting)
add_dependencies(benchmarks fit_bench)

add_executable(continuum_bench continuum_bench.cpp)
target_link_libraries(continuum_bench PRIVATE granflow_pipeline granflow_continuum granflow_fitting granflow_io)
target_compile_definitions(continuum_bench PRIVATE GRANFLOW_SOURCE_DATA="${CMAKE_SOURCE_DIR}/data")
add_dependencies(benchmarks continuum_bench)

add_executable(engines_bench engines_bench.cpp)
target_link_libraries(engines_bench PRIVATE granflow_dem)
target_compile_definitions(engines_bench PRIVATE GRANFLOW_SOURCE_DATA="${CMAKE_SOURCE_DIR}/data")
add_dependencies(benchmarks engines_bench)

add_executable(training_cost_bench training_cost_bench.cpp)
target_link_libraries(training_cost_bench PRIVATE granflow_dem granflow_io)
target_compile_definitions(training_cost_bench PRIVATE GRANFLOW_SOURCE_DATA="${CMAKE_SOURCE_DIR}/data")
add_dependencies(benchmarks training_cost_bench)
