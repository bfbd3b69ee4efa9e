# cmake -P helper: compile the lcm-gen Java sources in SRC into JAR.
# Inputs: JAVAC, JAR_TOOL, LCM_JAR, SRC, CLASSES, JAR.
file(GLOB_RECURSE sources ${SRC}/*.java)
if(NOT sources)
  message(FATAL_ERROR "no Java sources under ${SRC}")
endif()
execute_process(COMMAND ${JAVAC} -nowarn -cp ${LCM_JAR} -d ${CLASSES} ${sources} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "javac failed (${rc})")
endif()
execute_process(COMMAND ${JAR_TOOL} cf ${JAR} -C ${CLASSES} . RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "jar failed (${rc})")
endif()
