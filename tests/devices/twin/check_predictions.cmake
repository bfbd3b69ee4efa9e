# After devices.twin.circle: capture's exit line says how many frames went
# out from a predicted shown state and how the board's reports judged them
# (services/capture/aravis_camera.cpp). Asserts that most frames were
# predicted (the wait for the board's report is what the prediction saves)
# and that no report contradicted a published prediction or could not check it.
#   cmake -DLOG=<run>/logs/capture.log -DMIN_PREDICTED=<n> -P check_predictions.cmake
if(NOT EXISTS "${LOG}")
  message(FATAL_ERROR "no capture log at ${LOG}")
endif()
file(READ "${LOG}" text)
string(REGEX MATCH "([0-9]+) frames published from a predicted shown state: ([0-9]+) confirmed by the device's report, ([0-9]+) contradicted, ([0-9]+) not checkable"
       line "${text}")
if(NOT line)
  message(FATAL_ERROR "${LOG}: no prediction summary (is capture.aravis.projector_state.predict on?)")
endif()
set(predicted ${CMAKE_MATCH_1})
set(confirmed ${CMAKE_MATCH_2})
set(contradicted ${CMAKE_MATCH_3})
set(unconfirmable ${CMAKE_MATCH_4})
message(STATUS "predicted ${predicted}, confirmed ${confirmed}, contradicted ${contradicted}, not checkable ${unconfirmable}")
if(predicted LESS MIN_PREDICTED)
  message(FATAL_ERROR "only ${predicted} frames predicted, expected >= ${MIN_PREDICTED}")
endif()
if(NOT contradicted EQUAL 0 OR NOT unconfirmable EQUAL 0)
  message(FATAL_ERROR "${contradicted} predictions contradicted and ${unconfirmable} not checkable by the board's reports")
endif()
# The last few can go out after the board's last report reached capture.
math(EXPR unchecked "${predicted} - ${confirmed}")
if(unchecked GREATER 4)
  message(FATAL_ERROR "${confirmed} of ${predicted} predictions confirmed: ${unchecked} were never checked")
endif()
