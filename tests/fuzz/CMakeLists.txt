# Fuzz targets (docs/fuzzing.md). Each fuzz_NAME.cpp is one target; it is
# built twice:
#   stickies-fuzz-NAME       with standalone_driver.cpp (any compiler): the
#                            seeds, then seeded mutations; ctest fuzz.NAME
#                            (label "fuzz") runs a short, deterministic batch.
#   stickies-libfuzzer-NAME  with libFuzzer, only when STICKIES_LIBFUZZER is
#                            on (scripts/fuzz: clang, ASan + UBSan, build-fuzz/).
option(STICKIES_LIBFUZZER "Build the libFuzzer binaries of tests/fuzz (clang)" OFF)

# name  runs-in-ctest  libraries / extra sources...
function(stickies_fuzz_target name runs)
  add_executable(stickies-fuzz-${name} fuzz_${name}.cpp standalone_driver.cpp)
  target_link_libraries(stickies-fuzz-${name} PRIVATE ${ARGN})
  target_include_directories(stickies-fuzz-${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME fuzz.${name} COMMAND stickies-fuzz-${name} --runs ${runs} --seed 1)
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  if(STICKIES_LIBFUZZER)
    add_executable(stickies-libfuzzer-${name} fuzz_${name}.cpp)
    target_link_libraries(stickies-libfuzzer-${name} PRIVATE ${ARGN})
    target_include_directories(stickies-libfuzzer-${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_options(stickies-libfuzzer-${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(stickies-fuzz-all stickies-libfuzzer-${name})
  endif()
  add_dependencies(stickies-fuzz-all stickies-fuzz-${name})
endfunction()

add_custom_target(stickies-fuzz-all)
set(STICKIES_FUZZ_CONFIG_SOURCES ${PROJECT_SOURCE_DIR}/services/rig_sim/sim_config.cpp
                                 ${PROJECT_SOURCE_DIR}/services/projector/window_config.cpp)
stickies_fuzz_target(lcm_frame 20000 stickies_service_support)
stickies_fuzz_target(lcm_templates 20000 stickies_controller_logic)
stickies_fuzz_target(lcm_projector_cmd 20000 stickies_controller_logic stickies_projector_check)
stickies_fuzz_target(lcm_messages 20000 stickies_service_support)
stickies_fuzz_target(controller 20000 stickies_controller_logic stickies_projector_check)
stickies_fuzz_target(config 20000 stickies_capture_aravis stickies_projector_usb stickies_projector_logic
                     stickies_surface_tracker_logic stickies_rig)
stickies_fuzz_target(trajectory_csv 20000 stickies_rig)
stickies_fuzz_target(content_image 5000 stickies_content)
stickies_fuzz_target(usb_protocol 20000 stickies_common)
stickies_fuzz_target(supervisor_config 20000 stickies_common)
stickies_fuzz_target(camera_buffer 20000 stickies_capture_aravis)
foreach(t stickies-fuzz-config stickies-libfuzzer-config)
  if(TARGET ${t})
    target_sources(${t} PRIVATE ${STICKIES_FUZZ_CONFIG_SOURCES})
    target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/services/rig_sim ${PROJECT_SOURCE_DIR}/services/projector)
  endif()
endforeach()

# The controller fed garbage: an ordinary unit test, also
# labelled fuzz. The tests of the bugs the targets found sit with the code
# they fixed (docs/fuzzing.md lists them).
add_executable(stickies-fuzz-tests test_controller_garbage.cpp)
target_include_directories(stickies-fuzz-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/services/controller)
target_link_libraries(stickies-fuzz-tests PRIVATE stickies_controller_logic stickies_projector_check GTest::gtest_main)
stickies_discover_tests(stickies-fuzz-tests unit fuzz)
