# The LCM contract: C++ headers (header-only target `stickies_lcmtypes`), the
# Python package `stickies` and, where javac exists, a jar that lcm-spy loads
# to decode our channels.
file(GLOB STICKIES_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(LCM_CPP_OUT ${CMAKE_BINARY_DIR}/lcmtypes/cpp)
set(LCM_HEADERS)
foreach(lcm_file ${STICKIES_LCM_FILES})
  get_filename_component(type_name ${lcm_file} NAME_WE)
  list(APPEND LCM_HEADERS ${LCM_CPP_OUT}/stickies/${type_name}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${LCM_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${LCM_CPP_OUT}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${LCM_CPP_OUT} ${STICKIES_LCM_FILES}
  # lcm-gen's decoders trust string lengths and array counts: harden_decode.cmake.
  COMMAND ${CMAKE_COMMAND} -DDIR=${LCM_CPP_OUT} -P ${CMAKE_CURRENT_SOURCE_DIR}/harden_decode.cmake
  DEPENDS ${STICKIES_LCM_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/harden_decode.cmake
  COMMENT "lcm-gen --cpp lcmtypes/*.lcm")
add_custom_target(stickies_lcmtypes_gen DEPENDS ${LCM_HEADERS})
add_library(stickies_lcmtypes INTERFACE)
add_library(stickies::lcmtypes ALIAS stickies_lcmtypes)
add_dependencies(stickies_lcmtypes stickies_lcmtypes_gen)
# Installed and exported as stickies::lcmtypes (cmake/StickiesInstall.cmake).
set_target_properties(stickies_lcmtypes PROPERTIES EXPORT_NAME lcmtypes)
target_include_directories(stickies_lcmtypes INTERFACE $<BUILD_INTERFACE:${LCM_CPP_OUT}>
                                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(stickies_lcmtypes INTERFACE PkgConfig::LCM)
# lcm_coretypes.h decodes a double by writing it through an int64_t*: with
# strict aliasing, GCC -O2 folds the read of a value-initialised double field
# to its old value (truth_t{}.alignment_rms_px decoded as 0). Every user of
# the generated types needs this.
target_compile_options(stickies_lcmtypes INTERFACE -fno-strict-aliasing)

# Python: the stickies package (lcm-gen --python), plain `struct` code; only
# LCM I/O needs Python's `lcm` module (docs/lcm-tools.md).
set(LCM_PY_OUT ${CMAKE_BINARY_DIR}/lcmtypes/python)
set(LCM_PY_FILES ${LCM_PY_OUT}/stickies/__init__.py)
foreach(lcm_file ${STICKIES_LCM_FILES})
  get_filename_component(type_name ${lcm_file} NAME_WE)
  list(APPEND LCM_PY_FILES ${LCM_PY_OUT}/stickies/${type_name}.py)
endforeach()
add_custom_command(
  OUTPUT ${LCM_PY_FILES}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${LCM_PY_OUT}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${LCM_PY_OUT}
  COMMAND ${LCM_GEN} --python --ppath ${LCM_PY_OUT} ${STICKIES_LCM_FILES}
  # lcm-gen's byte arrays start as a str, which its encode() refuses: fix_python.cmake.
  COMMAND ${CMAKE_COMMAND} -DDIR=${LCM_PY_OUT} -P ${CMAKE_CURRENT_SOURCE_DIR}/fix_python.cmake
  DEPENDS ${STICKIES_LCM_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/fix_python.cmake
  COMMENT "lcm-gen --python lcmtypes/*.lcm")
add_custom_target(stickies_lcmtypes_py ALL DEPENDS ${LCM_PY_FILES})
set(STICKIES_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the Python package `stickies` is installed, relative to the prefix")

find_package(Java COMPONENTS Development QUIET)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND LCM_JAR)
  set(LCM_JAVA_OUT ${CMAKE_BINARY_DIR}/lcmtypes/java)
  set(STICKIES_TYPES_JAR ${CMAKE_BINARY_DIR}/lcmtypes/stickies_lcmtypes.jar)
  add_custom_command(
    OUTPUT ${STICKIES_TYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${LCM_JAVA_OUT}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${LCM_JAVA_OUT}/src ${LCM_JAVA_OUT}/classes
    COMMAND ${LCM_GEN} --java --jpath ${LCM_JAVA_OUT}/src ${STICKIES_LCM_FILES}
    COMMAND ${CMAKE_COMMAND} -DJAVAC=${Java_JAVAC_EXECUTABLE} -DJAR_TOOL=${Java_JAR_EXECUTABLE}
            -DLCM_JAR=${LCM_JAR} -DSRC=${LCM_JAVA_OUT}/src -DCLASSES=${LCM_JAVA_OUT}/classes
            -DJAR=${STICKIES_TYPES_JAR} -P ${CMAKE_CURRENT_SOURCE_DIR}/build_jar.cmake
    DEPENDS ${STICKIES_LCM_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/build_jar.cmake
    COMMENT "lcm-gen --java + javac -> stickies_lcmtypes.jar (for lcm-spy)")
  add_custom_target(stickies_lcmtypes_jar ALL DEPENDS ${STICKIES_TYPES_JAR})
else()
  message(STATUS "javac or lcm.jar not found: the lcm-spy jar of our types is not built")
endif()

# Installed: the contract (.lcm), its generated C++ headers and Python package, for
# downstream projects (find_package(stickies), cmake/StickiesInstall.cmake).
install(FILES ${STICKIES_LCM_FILES} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/stickies/lcmtypes)
install(FILES ${LCM_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/stickies)
install(FILES ${LCM_PY_FILES} DESTINATION ${STICKIES_PYTHON_INSTALL_DIR}/stickies)
if(TARGET stickies_lcmtypes_jar)
  install(FILES ${STICKIES_TYPES_JAR} DESTINATION ${CMAKE_INSTALL_DATADIR}/java)
endif()
