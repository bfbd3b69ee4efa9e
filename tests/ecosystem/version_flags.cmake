# cmake -DBIN=<dir> -DPROGRAMS=<a,b,...> -DVERSION=<project version> -P version_flags.cmake
# Every program in PROGRAMS, run with --version, exits 0 within 10 s and
# prints "<its name> VERSION".
string(REPLACE "," ";" PROGRAMS "${PROGRAMS}")
string(REPLACE "." "[.]" version_re "${VERSION}")
foreach(p ${PROGRAMS})
  execute_process(COMMAND ${BIN}/${p} --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  TIMEOUT 10)
  string(STRIP "${out}" out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "^${p} ${version_re}( |$)")
    message(FATAL_ERROR "${p} --version: exit ${rc}, printed '${out}' ${err} (expected '${p} ${VERSION} ...')")
  endif()
  message(STATUS "${p}: ${out}")
endforeach()
list(LENGTH PROGRAMS n)
message(STATUS "${n} programs print version ${VERSION}")
