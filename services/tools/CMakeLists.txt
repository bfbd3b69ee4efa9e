# Offline and helper tools: not processes of the loop, but programs users run
# beside it or after it (analysis, replay, evaluation, app assets, config
# resolution, the Aravis fake camera bridge).
add_subdirectory(eval)
add_subdirectory(analyze)
add_subdirectory(replay)
add_subdirectory(app_assets)
add_subdirectory(config_tool)
add_subdirectory(aravis_sim_bridge)
add_subdirectory(dmd_board)
