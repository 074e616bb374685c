# Benchmarks print tables (Google Benchmark or a bench program); `make bench` builds them.
add_custom_target(benchmarks)
add_executable(continuum_bench continuum_bench.cpp)
target_link_libraries(continuum_bench PRIVATE granflow_continuum granflow_fitting granflow_io)
target_compile_definitions(continuum_bench PRIVATE GRANFLOW_SOURCE_DATA="${CMAKE_SOURCE_DIR}/data")
add_dependencies(benchmarks continuum_bench)
