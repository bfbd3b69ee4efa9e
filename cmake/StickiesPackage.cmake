# `cpack -G DEB` in the build directory: one .deb of what `cmake --install`
# installs, under /usr. The shared libraries the binaries link (OpenCV, LCM,
# yaml-cpp, spdlog, Aravis, libusb, X11, libsystemd, ...) become Depends
# through dpkg-shlibdeps; the programs the installed tree runs are listed.
set(CPACK_PACKAGE_NAME stickies)
set(CPACK_PACKAGE_VENDOR "stickies")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "closed-loop projection mapping on moving surfaces (LCM services)")
set(CPACK_PACKAGE_CONTACT "stickies maintainers <stickies@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# lcm-logger (run.out recording), Java for lcm-spy and the types jar, Python
# for the scripts and the log reader.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "liblcm-bin, python3, python3-yaml")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "liblcm-java, default-jre, python3-matplotlib, python3-numpy, sox")
include(CPack)
