# Google Benchmark programs; run from a Release build (see docs/performance.md).
add_executable(bench_model bench_model.cpp)
target_link_libraries(bench_model PRIVATE osclab_model osclab_warnings benchmark::benchmark)
