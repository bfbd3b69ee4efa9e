add_executable(stickies-rig-sim main.cpp sim_config.cpp observer_view.cpp rig_messages.cpp)
target_link_libraries(stickies-rig-sim PRIVATE stickies_service_support stickies_content)
