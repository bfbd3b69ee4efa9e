# Tests of the usb backend (label "devices"): the wire protocol (pure unit
# tests), then the backend against a board played by umockdev
# (fake_board.cpp) inside the test binary, which runs under umockdev-wrapper
# (LD_PRELOAD of libumockdev-preload). Without umockdev the configure step
# fails rather than the tests being skipped: scripts/setup installs it.
add_executable(stickies-usb-protocol-tests test_projector_protocol.cpp)
target_link_libraries(stickies-usb-protocol-tests PRIVATE stickies_common GTest::gtest_main)
gtest_discover_tests(stickies-usb-protocol-tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "devices.usb."
                     PROPERTIES LABELS "unit;devices")
