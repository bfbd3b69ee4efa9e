# cmake -DBUILD=<stickies build dir> -DOUT=<scratch dir> -P deb_package.cmake
# `cpack -G DEB` builds one .deb whose Depends name the libraries the
# binaries link (dpkg-shlibdeps) and the programs the tree runs; unpacked
# with dpkg-deb -x, its stickies-supervisor answers --help and --version, and
# the systemd unit and the kernel drop-ins are in it.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

run(cpack -G DEB --config ${BUILD}/CPackConfig.cmake -B ${OUT})
file(GLOB debs ${OUT}/*.deb)
list(LENGTH debs n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one .deb in ${OUT}, found ${n}: ${debs}")
endif()
run(dpkg-deb -f ${debs} Package Depends)
message(STATUS "${run_out}")
foreach(dep liblcm libopencv libyaml-cpp liblcm-bin python3)
  if(NOT run_out MATCHES "${dep}")
    message(FATAL_ERROR "${debs}: Depends does not name ${dep}:\n${run_out}")
  endif()
endforeach()

run(dpkg-deb -x ${debs} ${OUT}/root)
foreach(f usr/bin/stickies-supervisor usr/bin/stickies-controller usr/share/stickies/configs/sim.yaml
          usr/lib/systemd/system/stickies-supervisor.service usr/lib/sysctl.d/60-stickies.conf
          usr/lib/modprobe.d/stickies-usbfs.conf)
  if(NOT EXISTS ${OUT}/root/${f})
    message(FATAL_ERROR "${debs} has no /${f}")
  endif()
endforeach()
run(${OUT}/root/usr/bin/stickies-supervisor --help)
if(NOT run_out MATCHES "--config")
  message(FATAL_ERROR "the packaged stickies-supervisor --help does not name --config:\n${run_out}")
endif()
run(${OUT}/root/usr/bin/stickies-supervisor --version)
message(STATUS "${debs}: ${run_out}")
