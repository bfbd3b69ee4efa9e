add_executable(stickies-app-assets main.cpp)
target_link_libraries(stickies-app-assets PRIVATE stickies_content stickies_version CLI11::CLI11)
