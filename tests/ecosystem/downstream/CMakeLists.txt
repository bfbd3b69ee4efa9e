# A project outside stickies that uses its installed LCM types: what
# tests/ecosystem/install_find_package.cmake configures and builds.
cmake_minimum_required(VERSION 3.16)
project(stickies_downstream LANGUAGES CXX)
find_package(stickies 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_compile_features(downstream PRIVATE cxx_std_17)
target_link_libraries(downstream PRIVATE stickies::lcmtypes)
# Where the package config says the Python types are (checked by the test).
set(STICKIES_DOWNSTREAM_PYTHON_DIR ${stickies_PYTHON_DIR} CACHE PATH "" FORCE)
