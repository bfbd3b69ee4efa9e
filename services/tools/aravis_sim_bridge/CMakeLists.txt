# rig_sim's frames served as an in-process fake GigE Vision camera, so that
# the loop runs through the real Aravis path (docs/camera.md).
add_executable(stickies-aravis-sim-bridge aravis_sim_bridge.cpp gvsp_sender.cpp)
target_link_libraries(stickies-aravis-sim-bridge PRIVATE stickies_service_support PkgConfig::ARAVIS)
