# The supervisor against real processes (label "supervisor"): a fake child
# (fake_service.cpp) that can crash, hang, ignore SIGTERM; each case has its
# own LCM port (PORT, PORT+1 reserved).
add_executable(stickies-fake-service fake_service.cpp)
target_link_libraries(stickies-fake-service PRIVATE stickies_service_support)
add_executable(stickies-supervisor-test supervisor_test.cpp)
target_link_libraries(stickies-supervisor-test PRIVATE stickies_service_support)
add_dependencies(stickies-supervisor-test stickies-supervisor stickies-fake-service)
set(port 7741)
foreach(case kill9 sigstop flat crashloop ignore_term supervisor_kill rest_for_one bad_config two_hosts user_requests
             standby standby_rest_for_one)
  add_test(NAME supervisor.${case}
           COMMAND stickies-supervisor-test ${case} --bin-dir $<TARGET_FILE_DIR:stickies-supervisor>
                   --work ${CMAKE_BINARY_DIR}/test-out/supervisor --port ${port})
  set_tests_properties(supervisor.${case} PROPERTIES LABELS supervisor TIMEOUT 90)
  math(EXPR port "${port} + 2")
endforeach()
