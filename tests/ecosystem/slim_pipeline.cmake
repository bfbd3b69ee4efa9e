# cmake -DBIN=<dir> -DOUT=<scratch dir> -P slim_pipeline.cmake
# The pipeline services load no image or video I/O (common/CMakeLists.txt,
# docs/startup.md): a restarted one must be listening in milliseconds, and
# imgcodecs/videoio bring GDAL, GStreamer and FFmpeg (~220 libraries). And
# stickies-projector without stickies-projector-window beside it refuses
# projector.backend: window with one line that names the missing file.
set(pipeline stickies-capture stickies-surface-tracker stickies-fiducial-tracker stickies-controller stickies-projector)
foreach(p ${pipeline})
  execute_process(COMMAND ldd ${BIN}/${p} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ldd ${BIN}/${p}: exit ${rc}: ${err}")
  endif()
  string(REGEX MATCHALL "lib(opencv_imgcodecs|opencv_videoio|opencv_highgui|gdal|gstreamer|avcodec)[^ ]*" heavy "${out}")
  string(REGEX MATCHALL "\n" lines "${out}")
  list(LENGTH lines n)
  if(heavy)
    message(FATAL_ERROR "${p} loads ${heavy} (${n} libraries): image/video I/O belongs in stickies_rig/stickies_content")
  endif()
  message(STATUS "${p}: ${n} libraries, no image/video I/O")
endforeach()

file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(COPY ${BIN}/stickies-projector DESTINATION ${OUT})
execute_process(COMMAND ${OUT}/stickies-projector --set projector.backend=window
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 20)
set(all "${out}${err}")
if(rc EQUAL 0 OR NOT all MATCHES "stickies-projector-window")
  message(FATAL_ERROR "stickies-projector alone, backend window: exit ${rc}, said '${all}' "
                      "(expected a failure naming stickies-projector-window)")
endif()
message(STATUS "without stickies-projector-window: exit ${rc}: ${all}")
