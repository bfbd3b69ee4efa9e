# build/bin/stickies-bench: Google Benchmark, one binary for every benchmark.
add_executable(stickies-bench
  bench_tracking.cpp
  bench_render.cpp
)
target_link_libraries(stickies-bench PRIVATE stickies_test_support benchmark::benchmark)
