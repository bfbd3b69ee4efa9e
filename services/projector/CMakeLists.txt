add_library(stickies_projector_check STATIC command_check.cpp)
target_include_directories(stickies_projector_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickies_projector_check PUBLIC stickies_service_support)
# The service's decisions (projector_logic.h) and its config, a library so
# that tests/services/projector drives them without LCM or a clock.
add_library(stickies_projector_logic STATIC projector_logic.cpp projector_config.cpp)
target_link_libraries(stickies_projector_logic PUBLIC stickies_projector_check)
# The usb backend (libusb; docs/projector-protocol.md), a library so that
# tests/devices/usb drives the same code against a umockdev-played board.
add_library(stickies_projector_usb STATIC usb_config.cpp usb_command.cpp usb_link.cpp usb_projector.cpp)
target_include_directories(stickies_projector_usb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickies_projector_usb PUBLIC stickies_service_support PkgConfig::LIBUSB)
# Two binaries from one service. stickies-projector has the sim and usb
# backends and links no image or video I/O, so a restarted projector is
# listening in milliseconds (docs/startup.md). The window backend shows
# content from image and video files (stickies_content, X11): it lives in
# stickies-projector-window, which stickies-projector execs (same pid, same
# argv) when the config says projector.backend: window.
set(projector_sources main.cpp backend_factory.cpp sim_projector.cpp)
add_executable(stickies-projector ${projector_sources})
target_link_libraries(stickies-projector PRIVATE stickies_projector_logic stickies_projector_usb)
# The window backend (docs/window-projector.md): Xlib, RandR (monitors), Xext (MIT-SHM).
find_package(Threads REQUIRED)
pkg_check_modules(WINDOW_X11 REQUIRED IMPORTED_TARGET x11 xext xrandr)
add_executable(stickies-projector-window ${projector_sources} window_projector.cpp window_config.cpp window_x11.cpp)
target_compile_definitions(stickies-projector-window PRIVATE STICKIES_PROJECTOR_WINDOW=1)
target_link_libraries(stickies-projector-window PRIVATE stickies_projector_logic stickies_projector_usb
                      stickies_content PkgConfig::WINDOW_X11 Threads::Threads)
add_dependencies(stickies-projector stickies-projector-window)
