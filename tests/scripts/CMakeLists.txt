# scripts/stickies_scripts (label "scripts"): one ctest a test module, run
# with Debian's /usr/bin/python3 as the scripts are; the LCM log reader on a
# log written by lcm::LogFile, run.instance through stickies-config, and
# pyflakes over the package.
add_executable(stickies-scripts-log-writer supervisor_log_writer.cpp)
target_link_libraries(stickies-scripts-log-writer PRIVATE stickies_lcmtypes)
add_dependencies(stickies-scripts-log-writer stickies_lcmtypes_py)

set(STICKIES_SCRIPTS_PYTHON /usr/bin/python3)
set(STICKIES_SCRIPTS_ENV
    PYTHONPATH=${PROJECT_SOURCE_DIR}/scripts
    STICKIES_LCMTYPES_PY=${CMAKE_BINARY_DIR}/lcmtypes/python
    STICKIES_LOG_WRITER=$<TARGET_FILE:stickies-scripts-log-writer>
    STICKIES_BIN=$<TARGET_FILE_DIR:stickies-config>
    STICKIES_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    STICKIES_VERSION=${PROJECT_VERSION})
foreach(module lcmlog frames procs fault_eval soak_eval instance multihost cli help bench_loop)
  add_test(NAME scripts.${module}
           COMMAND ${STICKIES_SCRIPTS_PYTHON} -m unittest -v test_${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(scripts.${module} PROPERTIES LABELS scripts ENVIRONMENT "${STICKIES_SCRIPTS_ENV}")
endforeach()
# Exit 77 (skipped) where python3-pyflakes is not installed (scripts/setup installs it).
add_test(NAME scripts.pyflakes
         COMMAND sh -c "${STICKIES_SCRIPTS_PYTHON} -c 'import pyflakes' 2>/dev/null || exit 77; exec ${STICKIES_SCRIPTS_PYTHON} -m pyflakes ${PROJECT_SOURCE_DIR}/scripts/stickies_scripts ${CMAKE_CURRENT_SOURCE_DIR}")
set_tests_properties(scripts.pyflakes PROPERTIES LABELS scripts SKIP_RETURN_CODE 77)
