# stickies-analyze: the closed loop's report from an lcm-logger log or live.
add_library(stickies_analyze STATIC
  records.cpp decoders.cpp frame_class.cpp frame_metrics.cpp frames_csv.cpp service_report.cpp report.cpp
  loop_analysis.cpp frame_images.cpp browser_video.cpp sources.cpp clock_alignment.cpp)
target_include_directories(stickies_analyze PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickies_analyze PUBLIC stickies_common opencv_imgcodecs opencv_videoio stickies_lcmtypes stickies_service_support nlohmann_json::nlohmann_json)

add_executable(stickies-analyze main.cpp)
target_link_libraries(stickies-analyze PRIVATE stickies_analyze CLI11::CLI11)
target_compile_definitions(stickies-analyze PRIVATE STICKIES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
