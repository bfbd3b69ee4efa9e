# build/bin/stickies-bench: Google Benchmark, one binary for every benchmark.
add_executable(stickies-bench
  bench_tracking.cpp
  bench_render.cpp
)
# cv::findTransformECC (the ECC baseline) is in OpenCV's video module, needed only here.
find_package(OpenCV 4 REQUIRED COMPONENTS video)
target_link_libraries(stickies-bench PRIVATE stickies_test_support benchmark::benchmark opencv_video)

# The sender process and receive loop of the two transport benchmarks (support/sender_process.h).
add_library(stickies_bench_support STATIC support/sender_process.cpp)
target_include_directories(stickies_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# build/bin/stickies-bench-transport: one-way latency between two processes
# (LCM 200 B, inline frame, shm ring + notification; docs/realtime.md). The
# smoke test (--quick: 200 messages) only checks that it runs and loses
# nothing over LCM (200 B) and the shm ring + LCM notification (a UNIX
# datagram is run too); it asserts no timing.
add_executable(stickies-bench-transport bench_transport.cpp)
target_link_libraries(stickies-bench-transport PRIVATE stickies_bench_support stickies_service_support PkgConfig::LCM)
add_test(NAME bench.transport_smoke
  COMMAND stickies-bench-transport --quick --port 7862 --modes lcm200,ring_lcm,unix200,bus200 --fail-on-loss)
set_tests_properties(bench.transport_smoke PROPERTIES LABELS "bench" TIMEOUT 60)

# build/bin/stickies-bench-fanout: what the udpm messages a process does not
# subscribe to cost it, shared URL against a partition (docs/realtime.md).
# The smoke test checks that it runs and that the wanted messages arrive in
# both layouts; it asserts no timing.
add_executable(stickies-bench-fanout bench_fanout.cpp)
target_link_libraries(stickies-bench-fanout PRIVATE stickies_bench_support stickies_service_support PkgConfig::LCM)
add_test(NAME bench.fanout_smoke COMMAND stickies-bench-fanout --frames 200 --port 7874)
set_tests_properties(bench.fanout_smoke PROPERTIES LABELS "bench" TIMEOUT 60)
