add_executable(stickies-supervisor main.cpp child_process.cpp reinit_driver.cpp resume_keeper.cpp)
target_link_libraries(stickies-supervisor PRIVATE stickies_service_support)
