# How stickies fits other projects (label "ecosystem"): installed into a
# scratch prefix, it is found and used by a downstream CMake project. Needs
# the installed targets built (scripts/test builds everything).
add_test(NAME ecosystem.install_find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR} -DPYTHON=${Python3_EXECUTABLE}
          -DOUT=${CMAKE_BINARY_DIR}/test-out/ecosystem-install -P ${CMAKE_CURRENT_SOURCE_DIR}/install_find_package.cmake)
set_tests_properties(ecosystem.install_find_package PROPERTIES LABELS "ecosystem" TIMEOUT 120)

# The generated Python package (lcm-gen --python, build/lcmtypes/python) and
# the C++ types agree byte for byte, both ways (python_roundtrip.py).
add_executable(stickies-lcm-recode lcm_recode.cpp)
target_link_libraries(stickies-lcm-recode PRIVATE stickies_lcmtypes)
add_dependencies(stickies-lcm-recode stickies_lcmtypes_py)
add_test(NAME ecosystem.python_roundtrip
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_roundtrip.py $<TARGET_FILE:stickies-lcm-recode>
          ${CMAKE_BINARY_DIR}/lcmtypes/python ${CMAKE_BINARY_DIR}/test-out/ecosystem-python)
set_tests_properties(ecosystem.python_roundtrip PROPERTIES LABELS "ecosystem" TIMEOUT 60)

# The executables defined outside tests/ (the product's, not the tests'
# helpers), found in the build system: a new one is checked without being
# listed anywhere.
function(stickies_executables_under dir out)
  set(found "")
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE")
      list(APPEND found ${t})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d ${subdirs})
    if(NOT d STREQUAL "${PROJECT_SOURCE_DIR}/tests")
      stickies_executables_under(${d} sub)
      list(APPEND found ${sub})
    endif()
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
# Each of them is installed and answers --version (stickies_version.h) and
# --help with the current flag names.
stickies_executables_under(${PROJECT_SOURCE_DIR} STICKIES_PRODUCT_PROGRAMS)
string(REPLACE ";" "," product "${STICKIES_PRODUCT_PROGRAMS}")
string(REPLACE ";" "," installed "${STICKIES_INSTALLED_PROGRAMS}")
add_test(NAME ecosystem.version_flags
  COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE_DIR:stickies-rig-sim> "-DPROGRAMS=${product}" "-DINSTALLED=${installed}"
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/version_flags.cmake)
set_tests_properties(ecosystem.version_flags PROPERTIES LABELS "ecosystem" TIMEOUT 120)

# Subcommand options are outside the top-level --help that version_flags
# reads: stickies-app-assets video takes --duration-s, and the old --seconds
# still works (the same length) with a warning.
add_test(NAME ecosystem.app_assets_duration_flag COMMAND stickies-app-assets video --help)
set_tests_properties(ecosystem.app_assets_duration_flag PROPERTIES LABELS "ecosystem" TIMEOUT 30
  PASS_REGULAR_EXPRESSION "--duration-s" FAIL_REGULAR_EXPRESSION "--seconds")
add_test(NAME ecosystem.app_assets_old_seconds_warns
  COMMAND stickies-app-assets video ${CMAKE_BINARY_DIR}/test-out/app-assets-seconds.avi --seconds 0.25 --size 32)
set_tests_properties(ecosystem.app_assets_old_seconds_warns PROPERTIES LABELS "ecosystem" TIMEOUT 30
  PASS_REGULAR_EXPRESSION "6 frames.*--seconds is deprecated, use --duration-s|--seconds is deprecated, use --duration-s.*6 frames")

# The pipeline services stay slim (no image/video I/O libraries: restarts in
# milliseconds), and the window backend's binary is said to be missing when it is.
add_test(NAME ecosystem.slim_pipeline
  COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE_DIR:stickies-projector> -DOUT=${CMAKE_BINARY_DIR}/test-out/slim-pipeline
          -P ${CMAKE_CURRENT_SOURCE_DIR}/slim_pipeline.cmake)
set_tests_properties(ecosystem.slim_pipeline PROPERTIES LABELS "ecosystem" TIMEOUT 60)

# --print-config: the effective config, overrides and run.instance applied,
# from the supervisor and from a service (both through support::printConfig).
add_test(NAME ecosystem.print_config_supervisor
  COMMAND stickies-supervisor --config ${PROJECT_SOURCE_DIR}/configs/sim.yaml --set rig.camera_fps=517
          --set run.instance=3 --print-config)
set_tests_properties(ecosystem.print_config_supervisor PROPERTIES LABELS "ecosystem" TIMEOUT 30
  PASS_REGULAR_EXPRESSION "camera_fps: 517.*url: udpm://239.255.76.67:7673|url: udpm://239.255.76.67:7673.*camera_fps: 517")
add_test(NAME ecosystem.print_config_service
  COMMAND stickies-controller --config ${PROJECT_SOURCE_DIR}/configs/sim.yaml --set controller.kd=7.25 --print-config)
set_tests_properties(ecosystem.print_config_service PROPERTIES LABELS "ecosystem" TIMEOUT 30
  PASS_REGULAR_EXPRESSION "kd: 7.25")
# --config A --config B: B over A, --set on top, from one loader for every binary.
add_test(NAME ecosystem.config_layers_print
  COMMAND stickies-supervisor --config ${PROJECT_SOURCE_DIR}/configs/sim.yaml
          --config ${PROJECT_SOURCE_DIR}/configs/window_demo.yaml --set rig.camera_fps=517 --print-config)
set_tests_properties(ecosystem.config_layers_print PROPERTIES LABELS "ecosystem" TIMEOUT 30
  PASS_REGULAR_EXPRESSION "backend: window.*hang_inputs: 8|hang_inputs: 8.*backend: window")
add_test(NAME ecosystem.config_layers_later_wins
  COMMAND stickies-config --config ${PROJECT_SOURCE_DIR}/configs/sim.yaml
          --config ${PROJECT_SOURCE_DIR}/configs/window_demo.yaml rig.clock projector.backend run.seed)
set_tests_properties(ecosystem.config_layers_later_wins PROPERTIES LABELS "ecosystem" TIMEOUT 30
  PASS_REGULAR_EXPRESSION "^realtime\nwindow\n1\n$")
add_test(NAME ecosystem.config_layers_error_names_the_layer
  COMMAND stickies-controller --config ${PROJECT_SOURCE_DIR}/configs/sim.yaml
          --config ${CMAKE_CURRENT_SOURCE_DIR}/bad_layer.yaml)
set_tests_properties(ecosystem.config_layers_error_names_the_layer PROPERTIES LABELS "ecosystem" TIMEOUT 30
  PASS_REGULAR_EXPRESSION "bad_layer.yaml: controller.kd: expected a number")

# LCM_DEFAULT_URL is used when lcm.url is unset, and the ttl guard checks it
# (accepted only with lcm.multi_host: true): a service refuses a wide one.
add_test(NAME ecosystem.lcm_default_url_ttl_refused COMMAND stickies-controller)
set_tests_properties(ecosystem.lcm_default_url_ttl_refused PROPERTIES LABELS "ecosystem" TIMEOUT 30
  ENVIRONMENT "LCM_DEFAULT_URL=udpm://239.255.76.67:7667?ttl=1"
  PASS_REGULAR_EXPRESSION "LCM_DEFAULT_URL \\(lcm.url unset\\): ttl=1")

add_test(NAME ecosystem.print_config_bad_key
  COMMAND stickies-controller --config ${PROJECT_SOURCE_DIR}/configs/sim.yaml --set notakeyvalue --print-config)
set_tests_properties(ecosystem.print_config_bad_key PROPERTIES LABELS "ecosystem" TIMEOUT 30 WILL_FAIL TRUE)

# run.out=DIR holds every process's log (DIR/logs/NAME.log), and lcm-logger's
# rotation keys (run.logger_split_mb, run.logger_rotate) split the log.
add_test(NAME ecosystem.run_out_logs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_out_logs.sh $<TARGET_FILE_DIR:stickies-supervisor>
          ${PROJECT_SOURCE_DIR}/configs/sim.yaml ${CMAKE_BINARY_DIR}/test-out/run-out-logs 190)
set_tests_properties(ecosystem.run_out_logs PROPERTIES LABELS "ecosystem" TIMEOUT 120 RUN_SERIAL TRUE)

# sd_notify (READY, WATCHDOG from the loop, STOPPING) to a fake NOTIFY_SOCKET,
# and the systemd unit's keys; only where the supervisor has libsystemd.
if(LIBSYSTEMD_FOUND)
  add_test(NAME ecosystem.sd_notify
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sd_notify.py $<TARGET_FILE_DIR:stickies-supervisor>
            ${PROJECT_SOURCE_DIR}/configs/sim.yaml ${PROJECT_SOURCE_DIR}/packaging/systemd/stickies-supervisor.service 191)
  set_tests_properties(ecosystem.sd_notify PROPERTIES LABELS "ecosystem" TIMEOUT 180 RUN_SERIAL TRUE)
endif()

# cpack -G DEB from this build tree, then dpkg -i: Depends resolve on this
# system, the installed binaries run from outside the trees, the installed
# unit verifies, a short loop runs from /usr; dpkg --purge after, also on a
# failure. Skipped (exit 77, shown as such) when not root or when stickies
# is installed on the machine already (deb_install.sh).
add_test(NAME ecosystem.deb_install
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb_install.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
          ${CMAKE_BINARY_DIR}/test-out/deb ${PROJECT_VERSION} 192)
set_tests_properties(ecosystem.deb_install PROPERTIES LABELS "ecosystem" TIMEOUT 600 RUN_SERIAL TRUE
  SKIP_RETURN_CODE 77)
# The systemd unit passes systemd-analyze verify, which a broken copy does not.
add_test(NAME ecosystem.systemd_unit
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_unit.sh ${PROJECT_SOURCE_DIR}/packaging/systemd/stickies-supervisor.service
          $<TARGET_FILE_DIR:stickies-supervisor> ${CMAKE_BINARY_DIR}/test-out/systemd-unit)
set_tests_properties(ecosystem.systemd_unit PROPERTIES LABELS "ecosystem" TIMEOUT 60 SKIP_RETURN_CODE 77)
# BUILD_TESTING=OFF: the services without GoogleTest and Google Benchmark.
add_test(NAME ecosystem.no_testing_configure
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/test-out/no-testing
          -P ${CMAKE_CURRENT_SOURCE_DIR}/no_testing_configure.cmake)
set_tests_properties(ecosystem.no_testing_configure PROPERTIES LABELS "ecosystem" TIMEOUT 180)
