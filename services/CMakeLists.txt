# Each service is a thin main wiring common/ to LCM (support/ holds what
# they share). Tools that are not LCM services live here too, one folder
# each.
add_subdirectory(support)
add_subdirectory(rig_sim)
add_subdirectory(capture)
add_subdirectory(surface_tracker)
add_subdirectory(fiducial_tracker)
add_subdirectory(controller)
add_subdirectory(projector)
add_subdirectory(lcm_queue)
add_subdirectory(supervisor)
add_subdirectory(eval)
add_subdirectory(analyze)
add_subdirectory(replay)
add_subdirectory(app_assets)
add_subdirectory(config_tool)
