# `cmake --install build [--prefix P]`: the services and tools (bin/), configs
# and scripts (share/stickies/), the LCM types (lcmtypes/CMakeLists.txt) and
# a package config, so that a downstream project can
#   find_package(stickies REQUIRED)
#   target_link_libraries(app PRIVATE stickies::lcmtypes)
# Test, fuzz, fake and benchmark binaries are not installed.
include(CMakePackageConfigHelpers)

set(STICKIES_INSTALLED_PROGRAMS
    stickies-supervisor stickies-rig-sim stickies-capture stickies-aravis-sim-bridge
    stickies-surface-tracker stickies-fiducial-tracker stickies-controller stickies-projector stickies-projector-window
    stickies-eval stickies-analyze stickies-replay stickies-app-assets stickies-config)
# The twin's DMD board (configs/twin.yaml's projector launcher), built where umockdev is.
if(TARGET stickies-dmd-board)
  list(APPEND STICKIES_INSTALLED_PROGRAMS stickies-dmd-board)
endif()
install(TARGETS ${STICKIES_INSTALLED_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The LCM queue module is built by services/lcm_queue where present.
if(TARGET stickies-lcm-queue)
  install(TARGETS stickies-lcm-queue LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/stickies
                                     RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/stickies)
endif()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs DESTINATION ${CMAKE_INSTALL_DATADIR}/stickies)
# What the scripts' --version print (scripts/../VERSION, as in the source tree).
install(FILES ${PROJECT_SOURCE_DIR}/VERSION DESTINATION ${CMAKE_INSTALL_DATADIR}/stickies)
# The repository-only scripts (setup: apt + build, test, fuzz: build trees) stay out.
install(PROGRAMS
        scripts/app scripts/bench-loop scripts/demo scripts/evaluate scripts/experiment scripts/faults
        scripts/install-udev scripts/lcm-logger scripts/lcm-logplayer-gui scripts/lcm-spy scripts/reliability scripts/run-loop scripts/soak
        scripts/startup-times scripts/plot_eval.py scripts/plot_loop.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/stickies/scripts)
# The Python behind faults, soak, bench-loop and reliability; tree.sh: where the shell scripts run from.
install(DIRECTORY scripts/stickies_scripts DESTINATION ${CMAKE_INSTALL_DATADIR}/stickies/scripts
        FILES_MATCHING PATTERN "*.py" PATTERN "tree.sh")

# Kernel settings as drop-ins, read at boot (systemd-sysctl, modprobe): lib/,
# not the multiarch LIBDIR, which those tools do not search.
install(FILES packaging/sysctl.d/60-stickies.conf DESTINATION lib/sysctl.d)
install(FILES packaging/modprobe.d/stickies-usbfs.conf DESTINATION lib/modprobe.d)
install(FILES packaging/systemd/stickies-supervisor.service DESTINATION lib/systemd/system)

set(STICKIES_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/stickies)
install(TARGETS stickies_lcmtypes EXPORT stickiesTargets)
install(EXPORT stickiesTargets NAMESPACE stickies:: DESTINATION ${STICKIES_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/stickiesConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/stickiesConfig.cmake INSTALL_DESTINATION ${STICKIES_CMAKE_DIR}
                              PATH_VARS STICKIES_PYTHON_INSTALL_DIR)
# 0.x: a minor version may change the messages, so only the same minor matches.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/stickiesConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_BINARY_DIR}/stickiesConfig.cmake ${CMAKE_BINARY_DIR}/stickiesConfigVersion.cmake
        DESTINATION ${STICKIES_CMAKE_DIR})
