# Runs stickies-eval on tiny settings with a texture that is not a stand-in
# (OpenCV's lena.jpg from opencv-doc is one; we use box.png, a different
# image), then the plot script, and checks the outputs exist.
file(REMOVE_RECURSE ${OUT})
execute_process(
  COMMAND ${EVAL} --texture box=/usr/share/doc/opencv-doc/examples/data/box.png
          --rig ${SRC}/configs/rig.yaml --tracking ${SRC}/configs/tracking.yaml
          --trials 4 --captures 4 --sigma-f 2 --sigma-s 2 --threads 2 --out ${OUT}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "stickies-eval failed (${rc})")
endif()
execute_process(COMMAND /usr/bin/python3 ${SRC}/scripts/plot_eval.py ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plot_eval.py failed (${rc})")
endif()
foreach(f summary.json rms_surface.csv rms_fiducial.csv convergence.csv report.md rms_surface.png rms_fiducial.png
          cfreq_surface.png cfreq_fiducial.png rms_surface_no_interference.png cfreq_surface_by_texture.png)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "missing output ${f}")
  endif()
endforeach()
file(READ ${OUT}/summary.json js)
string(JSON n LENGTH "${js}" results)
if(NOT n EQUAL 9)
  message(FATAL_ERROR "summary.json: expected 9 result rows (3 methods x 3 cases), got ${n}")
endif()
string(JSON m GET "${js}" results 0 method)
string(JSON k GET "${js}" results 0 surface rms_by_iteration)
message(STATUS "summary.json: ${n} rows, first method ${m}")
