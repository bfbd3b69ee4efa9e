# Tests of the aravis camera backend (label "devices"; docs/camera.md).
# Every test that runs a fake GigE camera binds 127.0.0.1:3956 (GVCP has one
# fixed port), so they share one RESOURCE_LOCK and never run at the same time.

# (a) The backend against the stock arv-fake-gv-camera-0.8, started by each test.
add_executable(stickies-camera-tests test_aravis_backend.cpp)
target_link_libraries(stickies-camera-tests PRIVATE stickies_capture_aravis GTest::gtest_main)
gtest_discover_tests(stickies-camera-tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS devices RESOURCE_LOCK stickies_gige_lo TIMEOUT 90)
