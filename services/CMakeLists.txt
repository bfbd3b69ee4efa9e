# The loop's processes, one folder each: thin mains wiring common/ to LCM
# (support/ holds what they share; lcm_queue is the loggers' preload
# module). The offline tools live in tools/.
add_subdirectory(support)
add_subdirectory(rig_sim)
add_subdirectory(capture)
add_subdirectory(surface_tracker)
add_subdirectory(fiducial_tracker)
add_subdirectory(controller)
add_subdirectory(projector)
add_subdirectory(lcm_queue)
add_subdirectory(supervisor)
add_subdirectory(tools)
