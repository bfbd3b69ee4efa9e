# cmake -DBUILD=<stickies build dir> -DOUT=<scratch dir> -P deb_package.cmake
# `cpack -G DEB` builds one .deb (OUT/stickies_<version>_<arch>.deb) of what
# `cmake --install` installs, from the build tree as it is (no rebuild). Its
# Depends name the libraries the binaries link (dpkg-shlibdeps) and the
# programs the tree runs; unpacked with dpkg-deb -x, it holds every
# STICKIES_INSTALLED_FILES under /usr and its stickies-supervisor answers
# --help. The first step of deb_install.sh (which then dpkg -i's it).
include(${CMAKE_CURRENT_LIST_DIR}/install_steps.cmake)
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})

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
expect_installed(${OUT}/root/usr "${debs}")
run(${OUT}/root/usr/bin/stickies-supervisor --help)
if(NOT run_out MATCHES "--config")
  message(FATAL_ERROR "the packaged stickies-supervisor --help does not name --config:\n${run_out}")
endif()
file(REMOVE_RECURSE ${OUT}/root)
