# Each service is a thin main wiring common/ to LCM; they arrive with the
# closed-loop issue. Tools that are not LCM services live here too, one
# folder each.
add_subdirectory(eval)
add_subdirectory(analyze)
