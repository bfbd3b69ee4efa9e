# What the service mains share: LCM endpoint + heartbeat, the common flags,
# the frame inbox (ring or inline pixels), message <-> library conversions
# (convert.h; templates_msg.h: templates_t <-> TrackingTemplates).
add_library(stickies_service_support STATIC lcm_node.cpp service_main.cpp frame_inbox.cpp frame_source.cpp templates_msg.cpp
            fault_injection.cpp publish_counts.cpp standby.cpp shown_msg.cpp
            latest_frame.cpp frame_lag.cpp clock.cpp surface_pairing.cpp event_log_merge.cpp)
target_include_directories(stickies_service_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(stickies_service_support PUBLIC stickies_common stickies_lcmtypes CLI11::CLI11 spdlog::spdlog)
# stickies_version.h: --version (service_main.cpp, and any main that links this).
target_link_libraries(stickies_service_support PUBLIC stickies_version)
