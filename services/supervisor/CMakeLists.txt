add_executable(stickies-supervisor main.cpp supervisor.cpp status_cli.cpp recording.cpp paths.cpp child_process.cpp
                                   reinit_driver.cpp resume_keeper.cpp hang_watch.cpp systemd_notify.cpp spare_pool.cpp
                                   clock_sync.cpp)
target_link_libraries(stickies-supervisor PRIVATE stickies_service_support)
# sd_notify for the systemd unit (packaging/systemd): optional, without it the
# supervisor runs as before and Type=notify units do not fit.
pkg_check_modules(LIBSYSTEMD QUIET IMPORTED_TARGET libsystemd)
if(LIBSYSTEMD_FOUND)
  target_link_libraries(stickies-supervisor PRIVATE PkgConfig::LIBSYSTEMD)
  target_compile_definitions(stickies-supervisor PRIVATE STICKIES_HAVE_LIBSYSTEMD)
else()
  message(STATUS "libsystemd not found: stickies-supervisor without sd_notify (libsystemd-dev)")
endif()
# Where the LCM queue module is, relative to bin/: lib/ in the build tree,
# the install's library directory otherwise (services/lcm_queue).
target_compile_definitions(stickies-supervisor PRIVATE STICKIES_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
