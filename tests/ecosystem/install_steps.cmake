# include()d by the ecosystem scripts that install the project somewhere
# (install_find_package.cmake: cmake --install into a prefix;
# deb_package.cmake: cpack -G DEB, unpacked): the step runner and the files
# every install must hold, relative to its prefix (/usr in the .deb).

# run(COMMAND...): runs it; a non-zero exit is a FATAL_ERROR naming the
# command with its output. Its stdout is left in run_out.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

# The services and tools, the C++ and .lcm types, configs and scripts, the
# systemd unit and the kernel drop-ins (lib/, not the multiarch libdir).
set(STICKIES_INSTALLED_FILES
    bin/stickies-supervisor bin/stickies-controller bin/stickies-surface-tracker bin/stickies-analyze
    include/stickies/frame_t.hpp include/stickies/lcmtypes/frame_t.lcm
    share/stickies/configs/sim.yaml share/stickies/scripts/lcm-spy share/stickies/scripts/plot_loop.py
    lib/sysctl.d/60-stickies.conf lib/modprobe.d/stickies-usbfs.conf
    lib/systemd/system/stickies-supervisor.service)

# expect_installed(PREFIX WHAT): every STICKIES_INSTALLED_FILES under PREFIX,
# and no test, fuzz, fake or benchmark binary in PREFIX/bin.
function(expect_installed prefix what)
  foreach(f ${STICKIES_INSTALLED_FILES})
    if(NOT EXISTS ${prefix}/${f})
      message(FATAL_ERROR "${what}: not installed: ${prefix}/${f}")
    endif()
  endforeach()
  file(GLOB unwanted ${prefix}/bin/*test* ${prefix}/bin/*fuzz* ${prefix}/bin/*fake* ${prefix}/bin/*bench*)
  if(unwanted)
    message(FATAL_ERROR "${what}: test binaries installed: ${unwanted}")
  endif()
endfunction()
