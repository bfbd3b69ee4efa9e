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

# Every installed program answers --version with the project version
# (stickies_version.h).
set(STICKIES_VERSIONED_PROGRAMS ${STICKIES_INSTALLED_PROGRAMS})
string(REPLACE ";" "," versioned "${STICKIES_VERSIONED_PROGRAMS}")
add_test(NAME ecosystem.version_flags
  COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE_DIR:stickies-rig-sim> "-DPROGRAMS=${versioned}"
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/version_flags.cmake)
set_tests_properties(ecosystem.version_flags PROPERTIES LABELS "ecosystem" TIMEOUT 120)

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
add_test(NAME ecosystem.print_config_bad_key
  COMMAND stickies-controller --config ${PROJECT_SOURCE_DIR}/configs/sim.yaml --set notakeyvalue --print-config)
set_tests_properties(ecosystem.print_config_bad_key PROPERTIES LABELS "ecosystem" TIMEOUT 30 WILL_FAIL TRUE)
