add_executable(stickies-fiducial-tracker main.cpp)
target_link_libraries(stickies-fiducial-tracker PRIVATE stickies_service_support)
