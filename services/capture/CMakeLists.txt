add_executable(stickies-capture main.cpp backend_factory.cpp sim_camera.cpp aravis_camera.cpp)
target_link_libraries(stickies-capture PRIVATE stickies_service_support)
