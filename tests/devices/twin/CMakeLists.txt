# The twin (configs/twin.yaml, docs/twin.md): every pipeline service on its
# hardware backend, the camera served by stickies-aravis-sim-bridge (an
# Aravis fake GigE camera) and the DMD board played by stickies-dmd-board
# (umockdev), in lock-step. Labels devices and twin (ctest -L twin). Each
# run asserts that no STICKIES_FRAME carries the simulator's time
# (--no-sim-metadata). The fake camera binds 127.0.0.1:3956: the camera
# tests' RESOURCE_LOCK. LCM ports / rings: run.instance 73-76.
add_dependencies(stickies-loop-run stickies-aravis-sim-bridge stickies-dmd-board)
set(STICKIES_TWIN_CONFIG ${PROJECT_SOURCE_DIR}/configs/twin.yaml)
# Start-up initialisation and tracking on the circle (bounds as the
# projector_state Aravis loop, devices.camera.aravis_state_loop).
add_test(NAME devices.twin.circle
         COMMAND stickies-loop-run run --bin-dir $<TARGET_FILE_DIR:stickies-supervisor> --config ${STICKIES_TWIN_CONFIG}
                 --work ${CMAKE_BINARY_DIR}/test-out/loop --timeout-s 120 --name twin_circle --instance 73
                 --set transport.ring=/stk_twin_c --set rig.camera_ring=/stk_twin_cc --no-sim-metadata
                 --max-p95 1.3 --max-p50 0.7 --max-tracking-rms 0.9 --max-misaligned-shown 10
                 --min-tracked-fraction 0.97 --max-dropped 0)
# Re-initialisation after the sheet leaves the view for 0.5 s (bounds as
# devices.camera.aravis_state_recover).
add_test(NAME devices.twin.recover
         COMMAND stickies-loop-run recover --bin-dir $<TARGET_FILE_DIR:stickies-supervisor> --config ${STICKIES_TWIN_CONFIG}
                 --work ${CMAKE_BINARY_DIR}/test-out/loop --timeout-s 150 --name twin_recover --instance 74
                 --set transport.ring=/stk_twin_r --set rig.camera_ring=/stk_twin_rc --no-sim-metadata
                 --event leave --duration-s 2.5 --max-recovery-s 0.05 --max-p95 1.0 --max-shown-from-event 4
                 --max-p50-shift 0.1)
set_tests_properties(devices.twin.circle devices.twin.recover PROPERTIES LABELS "devices;twin"
                     RESOURCE_LOCK stickies_gige_lo RUN_SERIAL TRUE TIMEOUT 300 FIXTURES_REQUIRED stickies_twin_rings)
set_tests_properties(devices.twin.circle PROPERTIES FIXTURES_SETUP stickies_twin_circle_run)
# The circle run's capture published most frames from predicted shown states
# (common/device/shown_prediction.h), every one confirmed by the board's
# later report: 0 contradicted (400 frames; the start-up and the frames
# behind a late projector publication wait for the report).
add_test(NAME devices.twin.predictions
         COMMAND ${CMAKE_COMMAND} -DLOG=${CMAKE_BINARY_DIR}/test-out/loop/twin_circle/logs/capture.log
                 -DMIN_PREDICTED=300 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_predictions.cmake)
set_tests_properties(devices.twin.predictions PROPERTIES LABELS "devices;twin"
                     FIXTURES_REQUIRED stickies_twin_circle_run)
# Shake and spin: the same loop on the other two motions (4.5 s each on a
# quiet machine, 2026-12-22; about a minute each under a load of 10).
set(instance 75)
foreach(motion shake spin)
  add_test(NAME devices.twin.${motion}
           COMMAND stickies-loop-run run --bin-dir $<TARGET_FILE_DIR:stickies-supervisor> --config ${STICKIES_TWIN_CONFIG}
                   --work ${CMAKE_BINARY_DIR}/test-out/loop --timeout-s 120 --name twin_${motion}
                   --instance ${instance}
                   --set transport.ring=/stk_twin_${motion} --set rig.camera_ring=/stk_twin_${motion}c
                   --set rig.motion=${motion} --no-sim-metadata
                   --max-p95 1.3 --max-p50 0.7 --max-tracking-rms 0.9 --max-misaligned-shown 10
                   --min-tracked-fraction 0.97 --max-dropped 0)
  set_tests_properties(devices.twin.${motion} PROPERTIES LABELS "devices;twin" RESOURCE_LOCK stickies_gige_lo
                       RUN_SERIAL TRUE TIMEOUT 300 FIXTURES_REQUIRED stickies_twin_rings)
  math(EXPR instance "${instance} + 1")
endforeach()
add_test(NAME devices.twin.remove_rings
         COMMAND ${CMAKE_COMMAND} -E rm -f /dev/shm/stk_twin_c /dev/shm/stk_twin_cc /dev/shm/stk_twin_r
                 /dev/shm/stk_twin_rc /dev/shm/stk_twin_shake /dev/shm/stk_twin_shakec /dev/shm/stk_twin_spin
                 /dev/shm/stk_twin_spinc)
set_tests_properties(devices.twin.remove_rings PROPERTIES LABELS "devices;twin" FIXTURES_CLEANUP stickies_twin_rings)
