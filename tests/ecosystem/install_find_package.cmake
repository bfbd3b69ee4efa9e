# cmake -DBUILD=<stickies build dir> -DSRC=<source dir> -DPYTHON=<python3> -DOUT=<scratch dir>
#       -P install_find_package.cmake
# Installs the build into OUT/prefix, then configures, builds and runs
# tests/ecosystem/downstream against it (find_package(stickies), stickies::lcmtypes).
# Also checks that the install holds the services and not the test binaries,
# and that the installed Python package imports and encodes.
file(REMOVE_RECURSE ${OUT})
set(prefix ${OUT}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})

foreach(f bin/stickies-supervisor bin/stickies-surface-tracker bin/stickies-analyze
          include/stickies/frame_t.hpp include/stickies/lcmtypes/frame_t.lcm
          share/stickies/configs/sim.yaml share/stickies/scripts/lcm-spy
          lib/sysctl.d/60-stickies.conf lib/modprobe.d/stickies-usbfs.conf
          lib/systemd/system/stickies-supervisor.service)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
# The LCM queue module, where the build has it (services/lcm_queue).
if(EXISTS ${BUILD}/lib/libstickies-lcm-queue.so AND NOT EXISTS ${prefix}/lib/stickies/libstickies-lcm-queue.so)
  message(FATAL_ERROR "not installed: ${prefix}/lib/stickies/libstickies-lcm-queue.so")
endif()
file(GLOB unwanted ${prefix}/bin/*test* ${prefix}/bin/*fuzz* ${prefix}/bin/*fake* ${prefix}/bin/*bench*)
if(unwanted)
  message(FATAL_ERROR "test binaries installed: ${unwanted}")
endif()

run(${CMAKE_COMMAND} -S ${SRC}/tests/ecosystem/downstream -B ${OUT}/downstream-build -G Ninja
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${OUT}/downstream-build)
run(${OUT}/downstream-build/downstream)
message(STATUS "${run_out}")
if(NOT run_out MATCHES "downstream ok")
  message(FATAL_ERROR "downstream printed: ${run_out}")
endif()

# stickies_PYTHON_DIR of the package config, as the downstream project saw it.
file(STRINGS ${OUT}/downstream-build/CMakeCache.txt py_dir_line REGEX "^STICKIES_DOWNSTREAM_PYTHON_DIR:")
string(REGEX REPLACE "^[^=]*=" "" py_dir "${py_dir_line}")
if(NOT EXISTS ${py_dir}/stickies/__init__.py)
  message(FATAL_ERROR "no Python package in stickies_PYTHON_DIR '${py_dir}'")
endif()
# (Lines, not ";": run() would split the code at a ";".)
run(${CMAKE_COMMAND} -E env PYTHONPATH=${py_dir} ${PYTHON} -c
    "import stickies\nm = stickies.frame_t()\nm.seq = 5\nprint('python ok', stickies.frame_t.decode(m.encode()).seq)")
if(NOT run_out MATCHES "python ok 5")
  message(FATAL_ERROR "installed Python package: ${run_out}")
endif()
