# The service's decisions (surface_tracker_logic.h) as a library: the service
# links it, and so does tests/services/surface_tracker.
add_library(stickies_surface_tracker_logic STATIC surface_tracker_logic.cpp)
target_include_directories(stickies_surface_tracker_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickies_surface_tracker_logic PUBLIC stickies_service_support)
add_executable(stickies-surface-tracker main.cpp)
target_link_libraries(stickies-surface-tracker PRIVATE stickies_surface_tracker_logic)
