# stickies-replay: the trackers re-run offline on a recorded loop (loop.lcmlog
# + frames.lcmlog with STICKIES_FRAME_RECORD), compared with the logged poses.
add_library(stickies_replay STATIC replay.cpp)
target_include_directories(stickies_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickies_replay PUBLIC stickies_service_support nlohmann_json::nlohmann_json PkgConfig::LCM)

add_executable(stickies-replay main.cpp)
target_link_libraries(stickies-replay PRIVATE stickies_replay stickies_version CLI11::CLI11)
