# Tests of the window backend (label "devices"): stickies-projector with
# projector.backend=window under Xvfb, screenshots against the pictures of
# common/display (window_projector_test.cpp lists the cases and tolerances).
# Each case starts its own Xvfb (-displayfd: a free display) and uses its own
# LCM ports (PORT, PORT+1) in 7840-7859. Fails, never skips, without Xvfb.
find_package(Threads REQUIRED)
pkg_check_modules(WINDOW_TEST_X11 REQUIRED IMPORTED_TARGET x11 xrandr)
add_executable(stickies-window-projector-test window_projector_test.cpp xvfb_session.cpp)
target_link_libraries(stickies-window-projector-test PRIVATE stickies_service_support stickies_content PkgConfig::WINDOW_TEST_X11
                      nlohmann_json::nlohmann_json)
add_dependencies(stickies-window-projector-test stickies-projector stickies-projector-window stickies-supervisor stickies-rig-sim
                 stickies-capture stickies-surface-tracker stickies-fiducial-tracker stickies-controller
                 stickies-analyze)
set(port 7840)
foreach(case track bad_command blank init average bad_setup demo_loop display_lost monitor)
  add_test(NAME devices.window.${case}
           COMMAND stickies-window-projector-test ${case} --projector $<TARGET_FILE:stickies-projector>
                   --work ${CMAKE_BINARY_DIR}/test-out/window --port ${port}
                   --bin-dir $<TARGET_FILE_DIR:stickies-supervisor> --source ${PROJECT_SOURCE_DIR})
  set_tests_properties(devices.window.${case} PROPERTIES LABELS devices TIMEOUT 60)
  if(case STREQUAL demo_loop)  # six processes under the supervisor: 15-34 s measured, room for a loaded machine
    set_tests_properties(devices.window.${case} PROPERTIES TIMEOUT 90 RUN_SERIAL TRUE)
  endif()
  math(EXPR port "${port} + 2")
endforeach()

# The pure drawing code (common/display): unit tests.
add_executable(stickies-display-tests test_display.cpp)
target_link_libraries(stickies-display-tests PRIVATE stickies_rig GTest::gtest_main)
gtest_discover_tests(stickies-display-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
