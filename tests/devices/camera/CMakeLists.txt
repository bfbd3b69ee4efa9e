# Tests of the aravis camera backend (label "devices"; docs/camera.md).
# Every test that runs a fake GigE camera binds 127.0.0.1:3956 (GVCP has one
# fixed port), so they share one RESOURCE_LOCK and never run at the same time.

# (a) The backend against the stock arv-fake-gv-camera-0.8, started by each test.
add_executable(stickies-camera-tests test_aravis_backend.cpp)
target_link_libraries(stickies-camera-tests PRIVATE stickies_capture_aravis GTest::gtest_main)
target_compile_definitions(stickies-camera-tests PRIVATE STICKIES_CAPTURE_BIN="$<TARGET_FILE:stickies-capture>"
                                                    STICKIES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(stickies-camera-tests stickies-capture)
gtest_discover_tests(stickies-camera-tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "devices.camera."
                     PROPERTIES LABELS devices RESOURCE_LOCK stickies_gige_lo TIMEOUT 90)

# (b) The closed loop through the real Aravis path: rig_sim -> stickies-aravis-sim-bridge
# (in-process fake GigE camera) -> capture (backend aravis, pattern_source sim)
# -> trackers -> controller -> projector, under stickies-supervisor in
# lock-step (tests/loop/loop_run.cpp). Bounds as loop.circular (the same
# plant); measured at the first run: 400/400 frames delivered, 395 tracked,
# 0 dropped, alignment p50 0.49 p95 0.90 px, i.e. the sim backend's figures;
# 9 misaligned frames at the start of the motion, as loop.circular.
# Rings /stk_arv_loop*, LCM ports 7805-7806 (run.instance 69).
add_dependencies(stickies-loop-run stickies-aravis-sim-bridge)
add_test(NAME devices.camera.aravis_loop
         COMMAND stickies-loop-run run --bin-dir $<TARGET_FILE_DIR:stickies-supervisor>
                 --config ${CMAKE_CURRENT_SOURCE_DIR}/aravis_sim_loop.yaml
                 --work ${CMAKE_BINARY_DIR}/test-out/loop --timeout-s 90 --name arv_loop --instance 69
                 --set transport.ring=/stk_arv_loop --set rig.camera_ring=/stk_arv_loopc
                 --max-p95 1.3 --max-p50 0.7 --max-tracking-rms 0.9 --max-misaligned-shown 10)
set_tests_properties(devices.camera.aravis_loop PROPERTIES LABELS devices RESOURCE_LOCK stickies_gige_lo RUN_SERIAL TRUE TIMEOUT 150
                     FIXTURES_REQUIRED stickies_arv_rings)
# The same loop with what was shown taken only from the devices' reports
# (pattern_source projector_state): the projector service's shown-state
# history from rig_sim's device status, each exposure's slot from the GigE
# frame counter (common/device/exposure_map.h). Measured at the first run
# (2 s): 794 of 800 frames tracked, alignment p50 0.49 p95 0.79 px, 1 frame
# UNKNOWN (its state was reported later than capture waited); the bounds are
# aravis_loop's plus tracked >= 97 %.
add_test(NAME devices.camera.aravis_state_loop
         COMMAND stickies-loop-run run --bin-dir $<TARGET_FILE_DIR:stickies-supervisor>
                 --config ${CMAKE_CURRENT_SOURCE_DIR}/aravis_sim_loop.yaml
                 --work ${CMAKE_BINARY_DIR}/test-out/loop --timeout-s 90 --name arv_state_loop --instance 71
                 --set transport.ring=/stk_arv_sloop --set rig.camera_ring=/stk_arv_sloopc
                 --set capture.aravis.pattern_source=projector_state
                 --max-p95 1.3 --max-p50 0.7 --max-tracking-rms 0.9 --max-misaligned-shown 10
                 --min-tracked-fraction 0.97 --max-dropped 0)
# RUN_SERIAL like every loop test. It was out of the default run while the
# bridge sent a warm-up frame that sometimes reached capture and anchored its
# seq count one frame early (docs/camera.md); the bridge now sends only rig
# frames and capture sizes its socket buffer before the first one.
set_tests_properties(devices.camera.aravis_state_loop PROPERTIES LABELS devices RESOURCE_LOCK stickies_gige_lo RUN_SERIAL TRUE
                     TIMEOUT 150 FIXTURES_REQUIRED stickies_arv_rings)
# Re-initialisation on that path: the sheet leaves the view for 0.5 s; the
# init frames the projector shows again are mapped from its reports too.
add_test(NAME devices.camera.aravis_state_recover
         COMMAND stickies-loop-run recover --bin-dir $<TARGET_FILE_DIR:stickies-supervisor>
                 --config ${CMAKE_CURRENT_SOURCE_DIR}/aravis_sim_loop.yaml
                 --work ${CMAKE_BINARY_DIR}/test-out/loop --timeout-s 150 --name arv_state_recover --instance 72
                 --set transport.ring=/stk_arv_srec --set rig.camera_ring=/stk_arv_srecc
                 --set capture.aravis.pattern_source=projector_state
                 --event leave --duration-s 2.5 --max-recovery-s 0.05 --max-p95 1.0 --max-shown-from-event 4
                 --max-p50-shift 0.1)
set_tests_properties(devices.camera.aravis_state_recover PROPERTIES LABELS devices RESOURCE_LOCK stickies_gige_lo RUN_SERIAL TRUE
                     TIMEOUT 300 FIXTURES_REQUIRED stickies_arv_rings)
# The twin's camera cannot carry chunk data: the bridge refuses a client
# config with pattern_source line_status (exit 2, naming the key) before it
# opens anything.
add_test(NAME devices.camera.bridge_refuses_line_status
         COMMAND stickies-aravis-sim-bridge --config ${PROJECT_SOURCE_DIR}/configs/twin.yaml
                 --set capture.aravis.pattern_source=line_status)
set_tests_properties(devices.camera.bridge_refuses_line_status PROPERTIES LABELS devices RESOURCE_LOCK stickies_gige_lo
                     TIMEOUT 30 PASS_REGULAR_EXPRESSION
                     "capture\\.aravis\\.pattern_source: line_status needs the camera's chunk data")
# loop_run removes its own /stk_t_* rings; these are ours.
add_test(NAME devices.camera.remove_rings
         COMMAND ${CMAKE_COMMAND} -E rm -f /dev/shm/stk_arv_loop /dev/shm/stk_arv_loopc /dev/shm/stk_arv_sloop
                 /dev/shm/stk_arv_sloopc /dev/shm/stk_arv_srec /dev/shm/stk_arv_srecc)
set_tests_properties(devices.camera.remove_rings PROPERTIES LABELS devices FIXTURES_CLEANUP stickies_arv_rings)

# (c) Frame rate and latency through the fake (docs/camera.md has the
# figures of a longer run); here briefly, as a smoke test: frames arrive.
add_executable(stickies-aravis-bench aravis_bench.cpp)
target_link_libraries(stickies-aravis-bench PRIVATE stickies_capture_aravis)
add_test(NAME devices.camera.bench_smoke COMMAND stickies-aravis-bench --rates 400 --duration-s 1)
set_tests_properties(devices.camera.bench_smoke PROPERTIES LABELS devices RESOURCE_LOCK stickies_gige_lo TIMEOUT 60)

# (d) The backend's buffer and config checks without a camera (unit).
add_executable(stickies-camera-check-tests test_frame_check.cpp)
target_link_libraries(stickies-camera-check-tests PRIVATE stickies_capture_aravis GTest::gtest_main)
stickies_discover_tests(stickies-camera-check-tests unit devices)
