# cmake -DBUILD=<stickies build dir> -DSRC=<source dir> -DPYTHON=<python3> -DOUT=<scratch dir>
#       -P install_find_package.cmake
# Installs the build into OUT/prefix, then configures, builds and runs
# tests/ecosystem/downstream against it (find_package(stickies), stickies::lcmtypes).
# Also checks that the install holds the services and not the test binaries,
# and that the installed Python package imports and encodes.
file(REMOVE_RECURSE ${OUT})
set(prefix ${OUT}/prefix)

include(${CMAKE_CURRENT_LIST_DIR}/install_steps.cmake)

run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})

expect_installed(${prefix} "cmake --install")
# The LCM queue module, where the build has it (services/lcm_queue).
if(EXISTS ${BUILD}/lib/libstickies-lcm-queue.so AND NOT EXISTS ${prefix}/lib/stickies/libstickies-lcm-queue.so)
  message(FATAL_ERROR "not installed: ${prefix}/lib/stickies/libstickies-lcm-queue.so")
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
