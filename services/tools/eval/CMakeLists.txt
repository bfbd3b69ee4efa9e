add_executable(stickies-eval main.cpp)
target_link_libraries(stickies-eval PRIVATE stickies_content stickies_version CLI11::CLI11)
