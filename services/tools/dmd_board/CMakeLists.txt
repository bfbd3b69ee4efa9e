# The DMD board played by umockdev: the device the usb projector backend's
# tests talk to (tests/devices/usb) and the twin's board emulator
# stickies-dmd-board (configs/twin.yaml, docs/twin.md). Without umockdev
# neither is built (the tests then fail to configure: scripts/setup installs it).
pkg_check_modules(UMOCKDEV IMPORTED_TARGET GLOBAL umockdev-1.0)
if(UMOCKDEV_FOUND)
  add_library(stickies_umockdev_board STATIC umockdev_board.cpp)
  target_include_directories(stickies_umockdev_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(stickies_umockdev_board PUBLIC stickies_common PkgConfig::UMOCKDEV)
  add_executable(stickies-dmd-board dmd_board_main.cpp)
  target_link_libraries(stickies-dmd-board PRIVATE stickies_umockdev_board stickies_projector_usb stickies_service_support)
endif()
