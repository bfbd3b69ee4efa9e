# The controller's decisions (controller_logic.h) as a library: the service
# links it, and so do the tests that feed it garbage (tests/fuzz, tests/loop).
add_library(stickies_controller_logic STATIC controller_logic.cpp)
target_include_directories(stickies_controller_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickies_controller_logic PUBLIC stickies_service_support)
add_executable(stickies-controller main.cpp)
target_link_libraries(stickies-controller PRIVATE stickies_controller_logic)
