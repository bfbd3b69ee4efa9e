# An LD_PRELOAD module for LCM tools we do not build (lcm-logger): a deeper
# per-subscription receive queue (lcm_queue_capacity.cpp says why). Next to
# the binaries' bin/ as lib/, where the supervisor and scripts/lcm-logger
# look for it.
add_library(stickies-lcm-queue MODULE lcm_queue_capacity.cpp)
target_link_libraries(stickies-lcm-queue PRIVATE PkgConfig::LCM ${CMAKE_DL_LIBS})
set_target_properties(stickies-lcm-queue PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
