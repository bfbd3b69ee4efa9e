cmake_minimum_required(VERSION 3.25)
# VERSION: the one place of the project version (the binaries' and the
# scripts' --version, the package, the CMake package config).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/VERSION STICKIES_VERSION_FILE LIMIT_COUNT 1)
project(stickies VERSION ${STICKIES_VERSION_FILE} LANGUAGES CXX)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/VERSION)

# Release by default: the tracker's numbers only mean something optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

# Off: only the services, tools and LCM types are built, and neither
# GoogleTest nor Google Benchmark is needed (a packager's build).
option(BUILD_TESTING "Build the tests and benchmarks (needs GoogleTest and Google Benchmark)" ON)
option(STICKIES_WERROR "Treat warnings as errors (CI turns this on)" OFF)
add_compile_options(-Wall -Wextra)
if(STICKIES_WERROR)
  add_compile_options(-Werror)
endif()

find_package(PkgConfig REQUIRED)
# OpenCV's video module is only for the ECC baseline of tests/bench.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
# ArUco: the contrib module up to OpenCV 4.6 (Debian 12), objdetect's
# ArucoDetector from 4.7 on (Debian 13: 4.10); common/tracking/aruco_marker.cpp
# has the matching version guard.
if(OpenCV_VERSION VERSION_GREATER_EQUAL 4.7)
  find_package(OpenCV 4 REQUIRED COMPONENTS objdetect)
  set(STICKIES_OPENCV_ARUCO opencv_objdetect)
else()
  find_package(OpenCV 4 REQUIRED COMPONENTS aruco)
  set(STICKIES_OPENCV_ARUCO opencv_aruco)
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(hwy REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
# Used by the device backends; found now so a machine that lacks
# them fails at configure time, not later.
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
find_program(LCM_GEN lcm-gen REQUIRED)

# STICKIES_VERSION (stickies_version.h, target stickies_version): what every
# binary's --version prints. The git part is taken at configure time.
set(STICKIES_VERSION_STRING ${PROJECT_VERSION})
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} describe --always --dirty
                  OUTPUT_VARIABLE STICKIES_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                  RESULT_VARIABLE git_rc)
  if(git_rc EQUAL 0 AND STICKIES_GIT_DESCRIBE)
    set(STICKIES_VERSION_STRING "${PROJECT_VERSION} (git ${STICKIES_GIT_DESCRIBE})")
  endif()
endif()
configure_file(cmake/stickies_version.h.in ${CMAKE_BINARY_DIR}/generated/stickies_version.h @ONLY)
add_library(stickies_version INTERFACE)
target_include_directories(stickies_version INTERFACE ${CMAKE_BINARY_DIR}/generated)

add_subdirectory(lcmtypes)
add_subdirectory(common)
add_subdirectory(services)
include(cmake/StickiesInstall.cmake)
include(cmake/StickiesPackage.cmake)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
