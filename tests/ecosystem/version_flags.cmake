# cmake -DBIN=<dir> -DPROGRAMS=<a,b,...> -DINSTALLED=<a,b,...> -DVERSION=<project version> -P version_flags.cmake
# Every program in PROGRAMS (every executable built outside tests/) is
# installed (in INSTALLED), answers --version within 10 s with exit 0 and
# "<its name> VERSION", and --help with exit 0, naming --version and none of
# the old flag spellings (--bin, --seconds, --minutes, --soak-minutes:
# --bin-dir and --duration-s everywhere).
cmake_minimum_required(VERSION 3.25)
string(REPLACE "," ";" PROGRAMS "${PROGRAMS}")
string(REPLACE "," ";" INSTALLED "${INSTALLED}")
string(REPLACE "." "[.]" version_re "${VERSION}")
foreach(p ${PROGRAMS})
  if(NOT p IN_LIST INSTALLED)
    message(FATAL_ERROR "${p} is built outside tests/ but not installed (cmake/StickiesInstall.cmake)")
  endif()
  execute_process(COMMAND ${BIN}/${p} --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  TIMEOUT 10)
  string(STRIP "${out}" out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "^${p} ${version_re}( |$)")
    message(FATAL_ERROR "${p} --version: exit ${rc}, printed '${out}' ${err} (expected '${p} ${VERSION} ...')")
  endif()
  execute_process(COMMAND ${BIN}/${p} --help RESULT_VARIABLE rc OUTPUT_VARIABLE help ERROR_VARIABLE err TIMEOUT 10)
  if(NOT rc EQUAL 0 OR NOT help MATCHES "--version")
    message(FATAL_ERROR "${p} --help: exit ${rc}, does not name --version:\n${help}${err}")
  endif()
  foreach(old "--bin[ ,=]" "--bin$" "--seconds" "--minutes" "--soak-minutes")
    if(help MATCHES "${old}")
      message(FATAL_ERROR "${p} --help names an old spelling (${old}):\n${help}")
    endif()
  endforeach()
  message(STATUS "${p}: ${out}")
endforeach()
list(LENGTH PROGRAMS n)
if(n EQUAL 0)
  message(FATAL_ERROR "no programs to check")
endif()
message(STATUS "${n} programs print version ${VERSION} and answer --help")
