# Google Benchmark programs (not run by ctest: speed is measured, never asserted).
find_package(benchmark REQUIRED)
add_executable(bench_batch bench_batch.cpp)
target_link_libraries(bench_batch PRIVATE haptictwin_app_common benchmark::benchmark)
target_compile_options(bench_batch PRIVATE ${HAPTICTWIN_WARNINGS})
add_executable(bench_node_jitter bench_node_jitter.cpp)
target_link_libraries(bench_node_jitter PRIVATE haptictwin benchmark::benchmark)
target_compile_options(bench_node_jitter PRIVATE ${HAPTICTWIN_WARNINGS})
