include(GoogleTest)

# RUN_SERIAL on the closed-loop tests, the real-time soak and lcm-spy's JVM:
# each of them starts six or more processes plus lcm-logger, and when two
# ran side by side with the rest of the suite on two cores, lcm-logger lost
# a record now and then (a full-suite run at 58d6cf7: one TRUTH message
# missing in loop.camera_shake and in devices.window.demo_loop, while the
# same six tests passed 3 rounds of -j4 alone). They assert complete logs.

# gtest_discover_tests(... PROPERTIES LABELS "a;b") applies only the first
# label; this discovers the tests and gives every one of them all `labels`
# (an include file that runs after the discovered tests are declared).
function(stickies_discover_tests target)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_LIST ${target}_discovered)
  set(labels "${ARGN}")  # a ;-list, written as is: one quoted list argument in the include file
  set(f ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
  file(WRITE ${f} "if(${target}_discovered)\n  set_tests_properties(\${${target}_discovered} PROPERTIES LABELS \"${labels}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${f})
endfunction()

add_library(stickies_test_support STATIC support/synthetic.cpp support/naive_esm.cpp)
target_include_directories(stickies_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(stickies_test_support PUBLIC stickies_content)

# Unit tests of common/: one binary, one ctest entry per test case.
add_executable(stickies-unit-tests
  common/geometry/test_geometry.cpp
  common/tracking/test_esm.cpp
  common/tracking/test_fiducial_pattern.cpp
  common/tracking/test_surface_tracker.cpp
  common/tracking/test_fiducial_tracker.cpp
  common/tracking/test_initialiser.cpp
  common/tracking/test_init_warm_up.cpp
  common/tracking/test_init_motion.cpp
  common/tracking/test_reacquire.cpp
  common/tracking/test_reacquire_near.cpp
  common/tracking/test_surface_prediction.cpp
  common/tracking/test_surface_chain.cpp
  common/tracking/test_loss_detector.cpp
  common/tracking/test_drawn_fiducial.cpp
  common/tracking/test_lock_check.cpp
  common/tracking/test_bad_input.cpp
  common/util/test_config.cpp
  common/util/test_config_layers.cpp
  common/util/test_run_instance.cpp
  common/control/test_controller.cpp
  common/control/test_display_timing.cpp
  common/transport/test_frame_ring.cpp
  common/supervision/test_reinit_machine.cpp
  common/supervision/test_owner_failover.cpp
  common/supervision/test_reinit_request_ids.cpp
  common/transport/test_local_bus.cpp
  common/util/test_pgm.cpp
  common/supervision/test_progress_watch.cpp
  common/supervision/test_proc_sample.cpp
  common/supervision/test_supervisor_config.cpp
  common/supervision/test_restart_policy.cpp
  common/supervision/test_liveness.cpp
  common/supervision/test_recording.cpp
  common/supervision/test_watchdog_feed.cpp
  common/supervision/test_user_request.cpp
  common/supervision/test_standby_policy.cpp
  common/supervision/test_clock_offset.cpp
  common/util/test_loop_mode.cpp
  common/util/test_realtime_policy.cpp
  common/util/test_stats.cpp
  common/util/test_prefaulted_buffer.cpp
  common/tracking/test_frame_pattern.cpp
  common/tracking/test_frame_crop.cpp
  common/device/test_shown_history.cpp
  common/device/test_exposure_map.cpp
  common/device/test_board_sequencer.cpp
  common/device/test_shown_prediction.cpp
)
target_link_libraries(stickies-unit-tests PRIVATE stickies_test_support GTest::gtest_main)
target_compile_definitions(stickies-unit-tests PRIVATE STICKIES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(stickies-unit-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
# A separate writer process for the frame ring's restart tests (test_frame_ring.cpp).
add_executable(stickies-ring-writer support/ring_writer_main.cpp)
target_link_libraries(stickies-ring-writer PRIVATE stickies_common)
add_dependencies(stickies-unit-tests stickies-ring-writer)
target_compile_definitions(stickies-unit-tests PRIVATE STICKIES_RING_WRITER="$<TARGET_FILE:stickies-ring-writer>")

# Counts heap allocations per tracking call: its own binary because it
# replaces the global operator new.
add_executable(stickies-alloc-tests common/tracking/test_allocations.cpp)
target_link_libraries(stickies-alloc-tests PRIVATE stickies_test_support GTest::gtest_main)
gtest_discover_tests(stickies-alloc-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# svc::LcmEndpoint over real LCM with the local bus (every message once, no
# allocation on the steady path), the process allocation counter, the frame
# inbox and the fiducial tracker's pairing of surface answers with frames.
add_executable(stickies-endpoint-tests services/support/test_lcm_endpoint.cpp services/support/test_stamped_publish.cpp
               services/support/test_latest_frame.cpp services/support/test_surface_pairing.cpp
               services/support/test_frame_inbox.cpp services/support/test_lcm_groups.cpp)
target_link_libraries(stickies-endpoint-tests PRIVATE stickies_service_support GTest::gtest_main)
gtest_discover_tests(stickies-endpoint-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The virtual rig (common/rig): models, homographies, trajectories, renderer, config.
add_executable(stickies-rig-tests common/rig/test_rig.cpp common/rig/test_render_fast_paths.cpp common/rig/test_rig_truth_anchor.cpp
               common/rig/test_rig_clocks.cpp common/rig/test_rig_command_intake.cpp common/rig/test_rig_lockstep_outage.cpp
               common/rig/test_observer_pattern.cpp)
target_link_libraries(stickies-rig-tests PRIVATE stickies_test_support GTest::gtest_main)
target_compile_definitions(stickies-rig-tests PRIVATE STICKIES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(stickies-rig-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Content and applications: sequence, sources, anchors, observer picture.
add_executable(stickies-content-tests common/content/test_content.cpp)
target_link_libraries(stickies-content-tests PRIVATE stickies_test_support GTest::gtest_main)
stickies_discover_tests(stickies-content-tests unit content)

# The LCM contract compiles (headers generated by lcm-gen) and round-trips.
add_executable(stickies-lcmtypes-tests lcmtypes/test_lcmtypes.cpp)
target_link_libraries(stickies-lcmtypes-tests PRIVATE stickies_lcmtypes GTest::gtest_main)
target_include_directories(stickies-lcmtypes-tests PRIVATE ${PROJECT_SOURCE_DIR}/services)  # support/lcm_decode.h
gtest_discover_tests(stickies-lcmtypes-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The small evaluation: procedural texture, few trials.
add_executable(stickies-eval-tests common/eval/test_eval.cpp)
target_link_libraries(stickies-eval-tests PRIVATE stickies_test_support GTest::gtest_main)
stickies_discover_tests(stickies-eval-tests unit eval)

# The controller's decisions (services/controller/controller_logic.h) that
# the law's tests do not reach: when the content may be seen, which frames
# are taken by seq.
add_executable(stickies-controller-tests services/controller/test_content_trust.cpp
               services/controller/test_horizon.cpp services/controller/test_seq_origin.cpp)
target_link_libraries(stickies-controller-tests PRIVATE stickies_controller_logic stickies_projector_check GTest::gtest_main)
gtest_discover_tests(stickies-controller-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The projector's decisions (services/projector/projector_logic.h): the
# gate's HOLD, content hidden on silence, refusal and stop, the watchdog,
# init frames; fed garbage like the controller (tests/fuzz/controller_garbage.h).
add_executable(stickies-projector-tests services/projector/test_projector_logic.cpp services/projector/test_projector_garbage.cpp)
target_include_directories(stickies-projector-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
target_link_libraries(stickies-projector-tests PRIVATE stickies_projector_logic stickies_controller_logic GTest::gtest_main)
stickies_discover_tests(stickies-projector-tests unit projector)

# The surface tracker's decisions (services/surface_tracker/surface_tracker_logic.h)
# on synthetic frames: init sets, chaining, waits, skips, re-acquisition,
# resume; and garbage.
add_executable(stickies-surface-tracker-tests services/surface_tracker/test_surface_tracker_logic.cpp
                                              services/surface_tracker/test_surface_tracker_crop.cpp
                                              services/surface_tracker/test_surface_tracker_garbage.cpp)
target_include_directories(stickies-surface-tracker-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
target_link_libraries(stickies-surface-tracker-tests PRIVATE stickies_surface_tracker_logic stickies_controller_logic
                      stickies_projector_check stickies_test_support GTest::gtest_main)
stickies_discover_tests(stickies-surface-tracker-tests unit surface_tracker)

# The tool end to end on tiny settings: files and figures come out.
add_test(NAME eval.tool_smoke
  COMMAND ${CMAKE_COMMAND} -DEVAL=$<TARGET_FILE:stickies-eval> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/test-out/eval-smoke -P ${CMAKE_CURRENT_SOURCE_DIR}/services/tools/eval_smoke.cmake)
set_tests_properties(eval.tool_smoke PROPERTIES LABELS "eval")

# The full evaluation is a script (scripts/evaluate), labelled heavy: not in
# the default run.
add_test(NAME eval.full COMMAND ${PROJECT_SOURCE_DIR}/scripts/evaluate ${CMAKE_BINARY_DIR}/test-out/eval-full)
set_tests_properties(eval.full PROPERTIES LABELS "heavy" TIMEOUT 1800)

# lcm-spy (scripts/lcm-spy) under Xvfb decodes our channels: a publisher of a
# few stickies messages, the Spy JVM, a probe that reads its channel table,
# and a screenshot in test-out/lcm-spy. Fails (does not skip) without java,
# Xvfb or netpbm: scripts/setup installs them.
add_executable(stickies-spy-publisher tools/spy_publisher.cpp)
target_link_libraries(stickies-spy-publisher PRIVATE stickies_lcmtypes)
if(TARGET stickies_lcmtypes_jar)
  set(STICKIES_SPY_JAR ${CMAKE_BINARY_DIR}/lcmtypes/stickies_lcmtypes.jar)
else()
  set(STICKIES_SPY_JAR "")
endif()
add_test(NAME tools.lcm_spy_xvfb
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/lcm_spy_xvfb.sh
          --jar "${STICKIES_SPY_JAR}" --publisher $<TARGET_FILE:stickies-spy-publisher>
          --out ${CMAKE_BINARY_DIR}/test-out/lcm-spy)
set_tests_properties(tools.lcm_spy_xvfb PROPERTIES LABELS "tools" TIMEOUT 120 RUN_SERIAL TRUE)
# scripts/lcm-logplayer-gui under Xvfb plays a log of 40 heartbeats (written
# with the generated Python types) that lcm-logger records byte for byte.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME tools.lcm_logplayer_gui_xvfb
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/lcm_logplayer_gui_xvfb.sh --python ${Python3_EXECUTABLE}
          --pydir ${CMAKE_BINARY_DIR}/lcmtypes/python --out ${CMAKE_BINARY_DIR}/test-out/lcm-logplayer-gui)
set_tests_properties(tools.lcm_logplayer_gui_xvfb PROPERTIES LABELS "tools" TIMEOUT 120 RUN_SERIAL TRUE)

# lcm-logger through scripts/lcm-logger keeps every message of a burst that
# LCM's 30-message subscription queue drops (services/lcm_queue).
add_executable(stickies-lcm-burst tools/lcm_burst.cpp)
target_link_libraries(stickies-lcm-burst PRIVATE PkgConfig::LCM)
add_dependencies(stickies-lcm-burst stickies-lcm-queue)
add_test(NAME tools.lcm_logger_complete
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/lcm_logger_complete.sh $<TARGET_FILE:stickies-lcm-burst>
          ${CMAKE_BINARY_DIR}/lib ${CMAKE_BINARY_DIR}/test-out/lcm-logger 7797)
set_tests_properties(tools.lcm_logger_complete PROPERTIES LABELS "tools" TIMEOUT 60)

add_subdirectory(bench)

# stickies-analyze (services/tools/analyze): a synthetic run with known values,
# offline from lcm-logger logs and live over multicast on a test-only port
# (udpm://239.255.76.67:7699), then the binary end to end.
add_library(stickies_analyze_synth STATIC services/tools/analyze/synth_log.cpp)
target_include_directories(stickies_analyze_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/analyze)
target_link_libraries(stickies_analyze_synth PUBLIC stickies_lcmtypes ${OpenCV_LIBS})
add_executable(stickies-analyze-tests services/tools/analyze/test_analyze.cpp services/tools/analyze/test_clock_alignment.cpp
                                      services/tools/analyze/test_browser_video.cpp)
target_link_libraries(stickies-analyze-tests PRIVATE stickies_analyze stickies_analyze_synth GTest::gtest_main)
stickies_discover_tests(stickies-analyze-tests unit analyze)
add_executable(stickies-analyze-synth services/tools/analyze/synth_main.cpp)
target_link_libraries(stickies-analyze-synth PRIVATE stickies_analyze_synth)
add_test(NAME analyze.tool_smoke
  COMMAND ${CMAKE_COMMAND} -DANALYZE=$<TARGET_FILE:stickies-analyze> -DSYNTH=$<TARGET_FILE:stickies-analyze-synth>
          -DOUT=${CMAKE_BINARY_DIR}/test-out/analyze-smoke -P ${CMAKE_CURRENT_SOURCE_DIR}/services/tools/analyze/analyze_smoke.cmake)
set_tests_properties(analyze.tool_smoke PROPERTIES LABELS "analyze")

# stickies-replay: templates conversion (unit) and a recorded run replayed (loop).
add_subdirectory(services/tools/replay)

# The closed loop's pieces: the rig's projector timeline, the
# projector's command checks, rig_sim's config and shorthands.
add_executable(stickies-loop-unit-tests
  common/rig/test_projector_timeline.cpp
  services/projector/test_command_check.cpp
  services/rig_sim/test_sim_config.cpp
  ${PROJECT_SOURCE_DIR}/services/rig_sim/sim_config.cpp
)
target_include_directories(stickies-loop-unit-tests PRIVATE ${PROJECT_SOURCE_DIR}/services/rig_sim)
target_link_libraries(stickies-loop-unit-tests PRIVATE stickies_projector_check stickies_rig GTest::gtest_main)
gtest_discover_tests(stickies-loop-unit-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The closed loop end to end (label "loop"): real processes through
# stickies-supervisor in lock-step, stickies-analyze, bounds on report.json
# (tests/loop/loop_run.cpp). Every test has its own run.instance (LCM ports
# 7667 + 2I and the next, shm rings *_iI: util/run_instance.h), so they run in parallel.
add_executable(stickies-loop-run loop/loop_run.cpp)
target_link_libraries(stickies-loop-run PRIVATE stickies_common CLI11::CLI11 nlohmann_json::nlohmann_json stickies_stats)
add_dependencies(stickies-loop-run stickies-config stickies-supervisor stickies-rig-sim stickies-capture stickies-surface-tracker
                 stickies-fiducial-tracker stickies-controller stickies-projector stickies-analyze)
set(STICKIES_LOOP_ARGS --bin-dir $<TARGET_FILE_DIR:stickies-supervisor> --config ${PROJECT_SOURCE_DIR}/configs/sim.yaml
                       --work ${CMAKE_BINARY_DIR}/test-out/loop --timeout-s 150)
function(stickies_recover_test name instance)
  add_test(NAME loop.${name}
           COMMAND stickies-loop-run recover ${STICKIES_LOOP_ARGS} --name ${name} --instance ${instance} ${ARGN})
  set_tests_properties(loop.${name} PROPERTIES LABELS loop TIMEOUT 300 RUN_SERIAL TRUE)
endfunction()

function(stickies_loop_test name mode instance)
  add_test(NAME loop.${name}
           COMMAND stickies-loop-run ${mode} ${STICKIES_LOOP_ARGS} --name ${name} --instance ${instance} ${ARGN})
  set_tests_properties(loop.${name} PROPERTIES LABELS loop TIMEOUT 240 RUN_SERIAL TRUE)
endfunction()
# Bounds: measured values (1 s, seed 1, lock-step: the same binary gives the
# same numbers every time) with ~40% margin, at f69cd26.
# misaligned_shown_frames: the sheet rests for rig.hold_s (0.1 s), then starts
# at full speed (500 mm/s on the circle); the controller needs ~10 frames to
# pick the velocity up, and shows TRACK content up to 3.4 px off meanwhile
# (frames 42-52 of circular: measured 9 frames, camera_shake 10). The bound
# is the measured count plus one or two: any new misaligned frame fails.
# circular: measured p50 0.49, p95 0.90, tracking p95 0.59, tracked 395 of 400 (5 init frames).
stickies_loop_test(circular run 22 --max-p95 1.3 --max-p50 0.7 --max-tracking-rms 0.9 --max-misaligned-shown 10)
# 0 heap allocations per frame in every pipeline service once it tracks
# (4 s: enough heartbeats for each one's steady window).
stickies_loop_test(no_allocations run 30 --duration-s 4 --max-allocs-per-frame 0 --max-misaligned-shown 15)
# static sheet: measured p50 0.40, p95 0.60, tracking p95 0.45.
stickies_loop_test(static run 23 --set rig.motion=static --max-p95 0.85 --max-p50 0.6 --max-tracking-rms 0.7)
# The camera shakes (6 Hz, 15 mm) while the sheet circles: measured p50 0.51, p95 1.04, tracking p95 0.60.
stickies_loop_test(camera_shake run 24 --set rig.camera_motion=shake --max-p95 1.5 --max-p50 0.75
                   --max-tracking-rms 0.9 --max-misaligned-shown 12)
# Pixels inline in STICKIES_FRAME on the bulk URL instead of the shm ring,
# cropped around the tracked quads: frames and answers come on two sockets,
# so runs are no longer equal to the bit; 4 runs on 2026-12-22 gave p50
# 0.47-0.50, p95 0.90-1.00 (whole frames alike). The loggers (scripts/lcm-logger's
# deeper LCM queue) record the bulk URL completely, so the log is checked
# like every other run's.
stickies_loop_test(inline run 25 --set transport.mode=inline --max-p95 1.3 --max-p50 0.7 --max-tracking-rms 0.9
                   --max-misaligned-shown 10)
# configs/one_url.yaml over sim.yaml: every channel on the control URL (no
# udpm groups), one logger; the log must be as complete (the publish counts)
# and the loop as good (bounds as loop.circular) as with the groups.
stickies_loop_test(one_url run 58 --overlay ${PROJECT_SOURCE_DIR}/configs/one_url.yaml --max-p95 1.3
                   --max-p50 0.7 --max-tracking-rms 0.9 --max-misaligned-shown 10)
# The start-up initialisation while the sheet already moves (rig.hold_s 0,
# the circle at full speed): the templates are sampled where the marker's
# sheet points were and the marker is found again on motion-compensated
# captures (tracking/init_motion.h). Measured 2026-12-22: p50 0.55, p95 1.02,
# tracking p95 0.75, 0 misaligned frames, initialised in the 5th attempt
# (without the compensation, i.e. --set tracking.init.motion_compensation=false:
# p50 4.33, 260 misaligned frames; with it but on ArUco's raw corners: p50
# 3.11, 357).
stickies_loop_test(moving_init run 56 --set rig.hold_s=0 --max-p95 1.35 --max-p50 0.75 --max-tracking-rms 0.9
                   --max-misaligned-shown 2)
# Seed 1 twice (identical reports but for wall-clock fields), seed 2 once (different).
stickies_loop_test(determinism determinism 26 --duration-s 0.5)
# A bad value in the main service's section, an unknown key in another
# service's section, a bad motion shorthand: non-zero exit within 15 s, the
# message names the file and the key, no process left.
stickies_loop_test(bad_camera_fps bad-config 27 --set rig.camera_fps=-1
                   --expect "configs/sim.yaml: rig.camera_fps: must be in (0, 5000]")
stickies_loop_test(bad_controller_key bad-config 28 --set controller.typo=1
                   --expect "configs/sim.yaml: controller.typo: unknown key")
# lcm-logplayer of a recorded log into a live analyser = the offline report.
add_test(NAME loop.logplayer_live
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/loop/logplayer_live.sh ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR}/configs/sim.yaml ${CMAKE_BINARY_DIR}/test-out/logplayer 32)
set_tests_properties(loop.logplayer_live PROPERTIES LABELS loop TIMEOUT 120 RUN_SERIAL TRUE)
# configs/two_hosts.yaml on two hosts joined only by a network (label
# "multihost"): three network namespaces on a bridge, one supervisor per
# host, lcm-logger in the third; bounds on the recorder's report, lock-step
# and real time (scripts/multihost). Needs root (exit 77 = skipped).
add_test(NAME multihost.two_hosts
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/multihost --bin-dir ${CMAKE_BINARY_DIR}/bin
                 --work ${CMAKE_BINARY_DIR}/test-out/multihost)
set_tests_properties(multihost.two_hosts PROPERTIES LABELS multihost TIMEOUT 240 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
# Real time held to the issue's goal (no drops, no losses, no restarts,
# alignment as in lock-step): for a quiet machine, so heavy.
add_test(NAME multihost.realtime_goal
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/multihost --mode realtime --realtime-goal
                 --bin-dir ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_BINARY_DIR}/test-out/multihost_goal)
set_tests_properties(multihost.realtime_goal PROPERTIES LABELS "multihost;heavy" TIMEOUT 240 RUN_SERIAL TRUE
                     SKIP_RETURN_CODE 77)
# Failover (docs/multihost.md, "Failover"): the vision host killed while it
# owns re-initialisation; the rig takes over (its status says so) or goes
# SAFE, per supervisor.reinit.on_owner_lost, and hands back when the vision
# host returns. Lock-step, about 4 s per case.
add_test(NAME multihost.failover
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/multihost --mode failover
                 --failover-case owner_dies_takeover --failover-case owner_dies_safe --failover-case owner_returns
                 --bin-dir ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_BINARY_DIR}/test-out/multihost_failover)
set_tests_properties(multihost.failover PROPERTIES LABELS multihost TIMEOUT 120 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
# The vision host killed while the rig owns and tracks, in real time: the
# projector's watchdog blanks within watchdog_ms + 150 ms, SAFE after
# fail_after_s. Heavy: it needs the real-time inline loop to track, which it
# does at nice 0 but not at nice 19 on the loaded shared machine.
add_test(NAME multihost.failover_realtime
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/multihost --mode failover --failover-case vision_dies
                 --bin-dir ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_BINARY_DIR}/test-out/multihost_failover_rt)
set_tests_properties(multihost.failover_realtime PROPERTIES LABELS "multihost;heavy" TIMEOUT 120 RUN_SERIAL TRUE
                     SKIP_RETURN_CODE 77)
# A network split (docs/multihost.md, "Network split"): the vision host's
# link cut instead of a kill. Lock-step, about 19 s at nice 19: both sides
# go SAFE (on_owner_lost: safe); or the vision side takes over, the link
# comes back, it hands back and the loop tracks again (takeover).
add_test(NAME multihost.split
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/multihost --mode split
                 --bin-dir ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_BINARY_DIR}/test-out/multihost_split)
set_tests_properties(multihost.split PROPERTIES LABELS multihost TIMEOUT 120 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
# The split in real time: the projector's watchdog blanks within watchdog_ms +
# 150 ms, both sides SAFE. Heavy, as multihost.failover_realtime.
add_test(NAME multihost.split_realtime
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/multihost --mode split --split-case split_blank
                 --bin-dir ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_BINARY_DIR}/test-out/multihost_split_rt)
set_tests_properties(multihost.split_realtime PROPERTIES LABELS "multihost;heavy" TIMEOUT 120 RUN_SERIAL TRUE
                     SKIP_RETURN_CODE 77)
stickies_loop_test(bad_motion bad-config 29 --set rig.motion=wobble
                   --expect "configs/sim.yaml: rig.plane.motion.type: unknown motion 'wobble'")
# An inline crop that cannot hold the trackers' own ROI would be refused on every frame.
stickies_loop_test(bad_crop_margin bad-config 56 --set transport.mode=inline --set transport.crop.margin_px=24
                   --expect "configs/sim.yaml: transport.crop.margin_px: must exceed the trackers' roi_margin_px (24)")

# Loss and re-initialisation, lock-step: the sheet leaves the
# camera's view for 0.5 s, or jumps 30 mm; the supervisor's state machine
# re-initialises and the alignment is good (< 2 px) again within the bound of
# the sheet being visible again. A sheet that stays away past fail_after_s:
# FAILED, SAFE (projector blanked), exit 3.
# After the first initialisation a loss re-acquires that surface in the
# WHITE frame (tracking/reacquire.h), so the same sheet points come back:
# the p50 before and after may differ by 0.1 px (truth is anchored to the
# first initialisation). From the event on, at most the frames already
# commanded when it happened show misaligned content (controller: content
# hidden while not trusted). Once the sheet can be seen again no init marker
# is shown (re-acquisition in the WHITE frame): at most the ARUCO and
# ARUCO_INV of a cycle begun while it was away (measured 2 for leave, 0 for
# jump, 2026-12-22).
stickies_recover_test(recover_leave 47 --event leave --duration-s 2.5 --max-recovery-s 0.05 --max-p95 1.0
                      --max-shown-from-event 4 --max-p50-shift 0.1
                      --max-marker-frames-once-visible 2)
stickies_recover_test(recover_jump 48 --event jump --duration-s 2.0 --max-recovery-s 0.05 --max-p95 1.0
                      --max-shown-from-event 4 --max-p50-shift 0.1
                      --max-marker-frames-once-visible 0)
# The same while the sheet moves on a circle (20 mm radius) all along, so it
# leaves and comes back moving, or jumps while moving: 1 Hz (125 mm/s) and
# 4 Hz (500 mm/s, the speed of rig.motion circular). Measured (lock-step):
# aligned again 12.5 / 32.5 ms after the sheet is back, 25 / 52.5 ms after
# the jump; 3 misaligned frames from the event on in each; p95 after 0.98 /
# 0.82 / 0.94 / 0.93 px; p50 moved by 0.02 / 0.00 / 0.01 / 0.05 px
# (docs/supervision.md, Re-acquisition).
stickies_recover_test(recover_leave_circle1 50 --event leave --circle-hz 1 --duration-s 2.5 --max-recovery-s 0.05
                      --max-p95 1.3 --max-shown-from-event 4 --max-p50-shift 0.1
                      --max-marker-frames-once-visible 2)
stickies_recover_test(recover_leave_circle4 51 --event leave --circle-hz 4 --duration-s 2.5 --max-recovery-s 0.05
                      --max-p95 1.3 --max-shown-from-event 4 --max-p50-shift 0.1
                      --max-marker-frames-once-visible 2)
stickies_recover_test(recover_jump_circle1 52 --event jump --circle-hz 1 --duration-s 2.5 --max-recovery-s 0.05
                      --max-p95 1.3 --max-shown-from-event 4 --max-p50-shift 0.1
                      --max-marker-frames-once-visible 0)
stickies_recover_test(recover_jump_circle4 53 --event jump --circle-hz 4 --duration-s 2.5 --max-recovery-s 0.075
                      --max-p95 1.3 --max-shown-from-event 4 --max-p50-shift 0.1
                      --max-marker-frames-once-visible 0)
stickies_recover_test(reinit_failed 49 --event leave --away-s 30 --duration-s 3.0 --expect-failed
                      --set supervisor.reinit.fail_after_s=0.5)
# The same while the sheet moves on the 4 Hz circle when it leaves: the
# searches near the predicted pose and over the whole frame find nothing,
# no frame is tracked and none shows content from 50 ms after it left.
stickies_recover_test(reinit_failed_circle4 57 --event leave --circle-hz 4 --away-s 30 --duration-s 3.0 --expect-failed
                      --set supervisor.reinit.fail_after_s=0.5)
# Warm standby (docs/supervision.md): kill -9 of a service once the loop
# tracks and its spare waits; the supervisor promotes exactly that spare and
# the last 0.1 s of frames are tracked and aligned (lock-step; the rig's wait
# for the dead service's answer ends at rig.lockstep_timeout_ms). The
# surface tracker's case promotes the rest_for_one chain after it too.
stickies_loop_test(standby_takeover takeover 54 --victim controller --duration-s 4)
stickies_loop_test(standby_takeover_surface takeover 55 --victim surface_tracker --duration-s 4)

# A pipeline service away while the sheet moves on the 4 Hz circle
# (rig.outage, common/rig/lockstep_outage.h): frozen before frame 400, the
# sheet moves on for D frames, then it is killed and the supervisor promotes
# its spare (resume) with the simulated clock stopped. D is the takeover
# measured in real time (scripts/faults --motion circular, 2026-12-22, load
# 5-11): kill -9 -> running again 25-31 ms (D = 12 frames, 30 ms); SIGSTOP
# -> detected and running again 54-58 ms for the trackers (D = 24, 60 ms).
# Every frame from the event on is checked. The goals (docs/supervision.md,
# "Outages in lock-step"): aligned again <= 20 frames (50 ms) after a kill,
# <= 40 (100 ms) after a SIGSTOP, <= 4 misaligned content frames, no init
# pattern. Measured 2026-12-22 in 5-6 runs each (one stop_surface run in a
# full loop suite under load: 51); the alignment bounds are the largest
# figure + 8-17 frames where the loop re-acquires, the goal where it is met
# (it resumes, the same frames run to run), and misaligned frames 8 + 1.
# Every test is labelled goal_unmet: none meets the misaligned goal, so each
# holds its honest bound.
#   case             aligned after  misaligned  init frames (markers)
#   kill9 capture         37             8          0
#   kill9 surface       24-31            8        2-6 (0-2)  once in 4: a full init cycle
#   kill9 fiducial        14             8          0        (alignment goal met)
#   kill9 controller      19             8          0        (alignment goal met)
#   kill9 projector       14             8          0        (alignment goal met)
#   stop surface        40-44            8        2-6 (0-2)  once in 5: a full init cycle
#   stop fiducial         31             8          0        (alignment goal met)
# (2026-12-22 13:31-13:33 UTC, 4 runs each, after the fiducial tracker's
# drawn-fiducial rule; before it, kill9 fiducial 26-28, projector 26-31,
# stop fiducial 53.)
# The ranges: the supervisor's re-initialisation request (mode_t) is not
# part of the lock-step, so the frame it reaches the loop at depends on the
# wall clock and the load (as in loop.recover_*). The misaligned frames are the stale
# content the device keeps showing while no command comes, until its own
# dead-man hides it after rig.device_hide_after_ms (20 ms = 8 frames, on
# the simulated clock in an outage); the projector's 10 ms hide runs in
# real time only.
function(stickies_outage_test name instance victim frames aligned shown init markers)
  add_test(NAME loop.${name}
           COMMAND stickies-loop-run outage ${STICKIES_LOOP_ARGS} --name ${name} --instance ${instance} --duration-s 1.5
                   --victim ${victim} --at-frame 400 --outage-frames ${frames} --max-aligned-after-frames ${aligned}
                   --max-shown-from-event ${shown} --max-init-frames ${init} --max-marker-frames ${markers})
  set_tests_properties(loop.${name} PROPERTIES LABELS "${ARGN}" TIMEOUT 240 RUN_SERIAL TRUE)
endfunction()
stickies_outage_test(outage_kill9_capture 59 capture 12 45 9 2 0 loop goal_unmet)
stickies_outage_test(outage_kill9_surface_tracker 60 surface_tracker 12 45 9 6 2 loop goal_unmet)
stickies_outage_test(outage_kill9_fiducial_tracker 61 fiducial_tracker 12 20 9 0 0 loop goal_unmet)
stickies_outage_test(outage_kill9_controller 62 controller 12 20 9 0 0 loop goal_unmet)
stickies_outage_test(outage_kill9_projector 63 projector 12 20 9 6 2 loop goal_unmet)
stickies_outage_test(outage_stop_surface_tracker 64 surface_tracker 24 61 9 6 2 loop goal_unmet)
stickies_outage_test(outage_stop_fiducial_tracker 66 fiducial_tracker 24 40 9 0 0 loop goal_unmet)

# The supervisor with fake children (label "supervisor"): tests/services/supervisor.
add_subdirectory(services/supervisor)

# The device backends against fakes (label "devices"): tests/devices.
add_subdirectory(devices)

# The applications (scripts/app): a 1 s run of the video-on-paper
# app in the default run (outputs exist, colour observer, content on the
# surface); every app at its full length is heavy. run.instance 147-151
# (ports 7961-7970).
set(STICKIES_APP_SMOKE ${PROJECT_SOURCE_DIR}/tests/apps/app_smoke.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
# Measured (lock-step, 1 s): p95 0.90 px, 9 misaligned frames (the start of
# the motion, as in loop.circular); bounds ~20 % and one frame above.
add_test(NAME apps.paper_video_short COMMAND ${STICKIES_APP_SMOKE} paper_video 147 1.0 1.1 10)
set_tests_properties(apps.paper_video_short PROPERTIES LABELS "apps;loop" TIMEOUT 300 RUN_SERIAL TRUE)
set(instance 148)
# p95 bounds: the 3 s lock-step figures (0.77, 0.50, 1.63, 1.27 px) plus ~20 %.
set(p95_paper_video 0.95)
set(p95_book_animation 0.65)
set(p95_map_annotations 1.95)
set(p95_guitar_visualiser 1.55)
# Misaligned frames shown, measured 2026-12-21 (3 s, lock-step): 9, 0, 31, 0.
# paper_video's 9 and 10 of map_annotations' are the start of the motion;
# map_annotations' shake puts 21 more frames over 2 px as shown, spread over
# the run. Bounds: the figure plus ~20 % and at least 3 frames.
set(mis_paper_video 12)
set(mis_book_animation 3)
set(mis_map_annotations 37)
set(mis_guitar_visualiser 3)
foreach(app paper_video book_animation map_annotations guitar_visualiser)
  add_test(NAME apps.${app}_full COMMAND ${STICKIES_APP_SMOKE} ${app} ${instance} 3.0 ${p95_${app}} ${mis_${app}})
  set_tests_properties(apps.${app}_full PROPERTIES LABELS "apps;heavy" TIMEOUT 600)
  math(EXPR instance "${instance} + 1")
endforeach()

# Security (label "security"; docs/reliability.md): LCM stays on the
# machine unless a config opts in, the supervisor uses no shell and refuses
# config paths outside --allowed-config-dir.
add_executable(stickies-security-tests security/test_security.cpp
                                       ${PROJECT_SOURCE_DIR}/services/supervisor/child_process.cpp)
target_include_directories(stickies-security-tests PRIVATE ${PROJECT_SOURCE_DIR}/services/supervisor)
target_compile_definitions(stickies-security-tests PRIVATE STICKIES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(stickies-security-tests PRIVATE stickies_service_support GTest::gtest_main)
stickies_discover_tests(stickies-security-tests security)
add_test(NAME security.allowed_config_dir_refuses
         COMMAND stickies-supervisor --allowed-config-dir ${CMAKE_BINARY_DIR} --config ${PROJECT_SOURCE_DIR}/configs/sim.yaml)
add_test(NAME security.allowed_config_dir_refuses_dotdot
         COMMAND stickies-supervisor --allowed-config-dir ${PROJECT_SOURCE_DIR}/configs
                 --config ${PROJECT_SOURCE_DIR}/configs/../tests/CMakeLists.txt)
set_tests_properties(security.allowed_config_dir_refuses security.allowed_config_dir_refuses_dotdot PROPERTIES
                     LABELS security PASS_REGULAR_EXPRESSION "outside the allowed config folders")
# Accepted: --status with the config from the allowed folder (1 s of listening on port 8030; no
# supervisor answers there, and the message shows the config was read).
add_test(NAME security.allowed_config_dir_accepts
         COMMAND stickies-supervisor --allowed-config-dir ${PROJECT_SOURCE_DIR}/configs/ --status
                 --config ${PROJECT_SOURCE_DIR}/configs/sim.yaml --set lcm.url=udpm://239.255.76.67:8030?ttl=0)
set_tests_properties(security.allowed_config_dir_accepts PROPERTIES LABELS security
                     PASS_REGULAR_EXPRESSION "no supervisor heard on STICKIES_SUPERVISOR [(]udpm://239.255.76.67:8030")

# Soak (label "soak"; docs/reliability.md): the injection points and
# publish counters, then a short real-time soak with faults (scripts/soak
# --check: every fault survived, no fd growth, no record lost).
add_executable(stickies-soak-tests services/support/test_soak_support.cpp)
target_link_libraries(stickies-soak-tests PRIVATE stickies_service_support GTest::gtest_main)
stickies_discover_tests(stickies-soak-tests soak)
add_test(NAME soak.short
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/soak --duration-s 30 --seed 1 --instance 172
                 --bin-dir $<TARGET_FILE_DIR:stickies-supervisor> --config ${PROJECT_SOURCE_DIR}/configs/sim.yaml
                 --out ${CMAKE_BINARY_DIR}/test-out/soak --check --max-lost-fraction 0.01)
set_tests_properties(soak.short PROPERTIES LABELS soak TIMEOUT 400 RUN_SERIAL TRUE)
# The loop as nobody (setpriv when run as root): shm, LCM and recording need no privilege.
add_test(NAME security.unprivileged_loop
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security/unprivileged_loop.sh $<TARGET_FILE_DIR:stickies-supervisor>
                 ${PROJECT_SOURCE_DIR}/configs/sim.yaml ${CMAKE_BINARY_DIR}/test-out/unprivileged 183)
set_tests_properties(security.unprivileged_loop PROPERTIES LABELS security TIMEOUT 200)

# scripts/stickies_scripts, the Python of the real-time scripts (label "scripts"): tests/scripts.
add_subdirectory(scripts)

# Fuzz targets (label "fuzz", a short deterministic run each) and the tests
# of what they found: tests/fuzz, docs/fuzzing.md.
add_subdirectory(fuzz)

# Install, find_package(stickies) from another project (label "ecosystem"): tests/ecosystem.
add_subdirectory(ecosystem)
