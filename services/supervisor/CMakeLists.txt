add_executable(stickies-supervisor main.cpp supervisor.cpp status_cli.cpp recording.cpp paths.cpp child_process.cpp
                                   reinit_driver.cpp resume_keeper.cpp hang_watch.cpp spare_pool.cpp)
target_link_libraries(stickies-supervisor PRIVATE stickies_service_support)
# Where the LCM queue module is, relative to bin/: lib/ in the build tree,
# the install's library directory otherwise (services/lcm_queue).
target_compile_definitions(stickies-supervisor PRIVATE STICKIES_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
