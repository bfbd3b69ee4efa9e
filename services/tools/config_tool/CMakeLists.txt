# stickies-config: config values as the services resolve them (scripts ask
# it for the ports and shm names of a run.instance).
add_executable(stickies-config main.cpp)
target_link_libraries(stickies-config PRIVATE stickies_common stickies_version CLI11::CLI11)
