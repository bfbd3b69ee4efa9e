# Run by ctest after the discovered protocol tests are declared
# (tests/devices/usb/CMakeLists.txt): they are unit tests of the device protocol.
if(stickies_usb_protocol_tests)
  set_tests_properties(${stickies_usb_protocol_tests} PROPERTIES LABELS "unit;devices")
endif()
