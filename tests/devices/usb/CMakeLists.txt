# Tests of the usb backend (label "devices"): the wire protocol (pure unit
# tests), then the backend against a board played by umockdev
# (services/tools/dmd_board/umockdev_board.cpp) inside the test binary, which runs under umockdev-wrapper
# (LD_PRELOAD of libumockdev-preload). Without umockdev the configure step
# fails rather than the tests being skipped: scripts/setup installs it.
add_executable(stickies-usb-protocol-tests test_projector_protocol.cpp)
target_link_libraries(stickies-usb-protocol-tests PRIVATE stickies_common GTest::gtest_main)
gtest_discover_tests(stickies-usb-protocol-tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "devices.usb."
                     TEST_LIST stickies_usb_protocol_tests)
# Two labels: gtest_discover_tests' PROPERTIES splits a list, so they are set
# by a script ctest runs after the discovered tests are declared.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/protocol_labels.cmake)

if(NOT TARGET stickies_umockdev_board)
  message(FATAL_ERROR "tests/devices/usb needs umockdev-1.0 (libumockdev-dev, umockdev): scripts/setup installs them")
endif()
find_program(UMOCKDEV_WRAPPER umockdev-wrapper REQUIRED)
add_executable(stickies-usb-board-tests test_usb_projector.cpp test_usb_service.cpp)
# test_usb_service.cpp runs the real service against the board.
add_dependencies(stickies-usb-board-tests stickies-projector)
target_compile_definitions(stickies-usb-board-tests PRIVATE STICKIES_PROJECTOR_BIN="$<TARGET_FILE:stickies-projector>"
                           STICKIES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(stickies-usb-board-tests PRIVATE stickies_projector_usb stickies_projector_check stickies_umockdev_board
                      GTest::gtest_main)
# One ctest entry per case, each in its own umockdev-wrapper (a fresh testbed
# and preload per process).
# A filter that matches nothing would "pass": each entry must report exactly
# one passed test.
set(STICKIES_ONE_PASSED "\\[  PASSED  \\] 1 test\\.")
foreach(case Connects CommandsArriveByteExact InvalidCommandIsNotSent StatusReachesBinaryFrame UnplugReplug
        MissingBoardAtStart StallsAreCleared ShortAndGarbageStatusIgnored SilentBoardTimesOut QueueOverflowDropsOldest
        CommandTimeouts SecondHostWaitsForTheInterface HotplugArrivalConnectsAtOnce SerialMustMatch
        ConfigErrors UdevRuleAndHardwareConfigAgree ReplayRecordedSession RoundTripRate)
  add_test(NAME devices.usb.board.${case}
           COMMAND ${UMOCKDEV_WRAPPER} $<TARGET_FILE:stickies-usb-board-tests> --gtest_filter=UsbBoard.${case})
  set_tests_properties(devices.usb.board.${case} PROPERTIES LABELS devices TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "${STICKIES_ONE_PASSED}")
endforeach()
# stickies-projector as a child process, LCM on ports 7820-7825 (7820-7839 are this folder's).
foreach(case EndToEnd LogsOncePerStateChange GarbageGeometryNeverReachesTheBoard)
  add_test(NAME devices.usb.service.${case}
           COMMAND ${UMOCKDEV_WRAPPER} $<TARGET_FILE:stickies-usb-board-tests> --gtest_filter=UsbService.${case})
  set_tests_properties(devices.usb.service.${case} PROPERTIES LABELS devices TIMEOUT 90
                       PASS_REGULAR_EXPRESSION "${STICKIES_ONE_PASSED}")
endforeach()
