# Benchmarks print tables (Google Benchmark or a bench program); `make bench` builds them.
add_custom_target(benchmarks)
add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE granflow_dem)
add_dependencies(benchmarks dem_bench)
