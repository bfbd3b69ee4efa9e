# The Aravis backend as a library: the service links it, and so do its
# tests (tests/devices/camera) and the sim bridge.
add_library(stickies_capture_aravis STATIC aravis_config.cpp aravis_latency.cpp aravis_session.cpp aravis_pattern.cpp aravis_camera.cpp aravis_frame_check.cpp)
target_include_directories(stickies_capture_aravis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickies_capture_aravis PUBLIC stickies_service_support PkgConfig::ARAVIS)

add_executable(stickies-capture main.cpp backend_factory.cpp sim_camera.cpp)
target_link_libraries(stickies-capture PRIVATE stickies_service_support stickies_capture_aravis)

