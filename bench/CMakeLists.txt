# Benchmarks print tables (Google Benchmark or a bench program); `make bench` builds them.
add_custom_target(benchmarks)
