add_library(stickies_projector_check STATIC command_check.cpp)
target_include_directories(stickies_projector_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickies_projector_check PUBLIC stickies_service_support)
# The usb backend (libusb; docs/projector-protocol.md), a library so that
# tests/devices/usb drives the same code against a umockdev-played board.
add_library(stickies_projector_usb STATIC usb_config.cpp usb_command.cpp usb_link.cpp usb_projector.cpp)
target_include_directories(stickies_projector_usb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickies_projector_usb PUBLIC stickies_service_support PkgConfig::LIBUSB)
add_executable(stickies-projector main.cpp backend_factory.cpp sim_projector.cpp window_projector.cpp)
target_link_libraries(stickies-projector PRIVATE stickies_projector_check stickies_projector_usb)
# The window backend (docs/window-projector.md): Xlib, RandR (monitors), Xext (MIT-SHM).
find_package(Threads REQUIRED)
pkg_check_modules(WINDOW_X11 REQUIRED IMPORTED_TARGET x11 xext xrandr)
target_sources(stickies-projector PRIVATE window_config.cpp window_x11.cpp)
target_link_libraries(stickies-projector PRIVATE PkgConfig::WINDOW_X11 Threads::Threads)
