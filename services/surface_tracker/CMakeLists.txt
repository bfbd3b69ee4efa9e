add_executable(stickies-surface-tracker main.cpp)
target_link_libraries(stickies-surface-tracker PRIVATE stickies_service_support)
