# How stickies fits other projects (label "ecosystem"): installed into a
# scratch prefix, it is found and used by a downstream CMake project. Needs
# the installed targets built (scripts/test builds everything).
add_test(NAME ecosystem.install_find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/test-out/ecosystem-install -P ${CMAKE_CURRENT_SOURCE_DIR}/install_find_package.cmake)
set_tests_properties(ecosystem.install_find_package PROPERTIES LABELS "ecosystem" TIMEOUT 120)
