# stickies-replay (services/tools/replay): the templates_t conversion it shares
# with the trackers (unit), and the replay of a fresh 0.5 s recording that
# must reproduce the logged corners (loop; own LCM ports and shm names).
add_executable(stickies-replay-tests ${PROJECT_SOURCE_DIR}/tests/services/support/test_templates_msg.cpp)
target_link_libraries(stickies-replay-tests PRIVATE stickies_test_support stickies_service_support GTest::gtest_main)
stickies_discover_tests(stickies-replay-tests unit replay)

add_test(NAME replay.loop_logged_inputs
  COMMAND ${CMAKE_COMMAND} -DSUPERVISOR=$<TARGET_FILE:stickies-supervisor> -DREPLAY=$<TARGET_FILE:stickies-replay>
          -DCONFIG=${PROJECT_SOURCE_DIR}/configs/sim.yaml -DOUT=${CMAKE_BINARY_DIR}/test-out/replay-loop
          -P ${CMAKE_CURRENT_SOURCE_DIR}/replay_loop.cmake)
set_tests_properties(replay.loop_logged_inputs PROPERTIES LABELS "loop;replay" TIMEOUT 300)
