add_executable(stickies-capture main.cpp sim_camera.cpp)
target_link_libraries(stickies-capture PRIVATE stickies_service_support)
