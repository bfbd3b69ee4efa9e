# Runs stickies-eval on tiny settings with a texture that is not a stand-in
# (OpenCV's lena.jpg from opencv-doc is one; we use baboon.jpg, a different
# image on which plain ESM loses the surface under interference), then the
# plot script; checks the outputs exist and that the summary counts as the
# paper does (every frequency over all trials).
set(TRIALS 8)
file(REMOVE_RECURSE ${OUT})
execute_process(
  COMMAND ${EVAL} --texture baboon=/usr/share/doc/opencv-doc/examples/data/baboon.jpg
          --rig ${SRC}/configs/rig.yaml --tracking ${SRC}/configs/tracking.yaml
          --trials ${TRIALS} --captures 4 --sigma-f 2 --sigma-s 2 --threads 2 --out ${OUT}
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

function(check_fraction what v)
  if(NOT v MATCHES "^[0-9.eE+-]+$" OR v LESS 0 OR v GREATER 1)
    message(FATAL_ERROR "summary.json: ${what} = '${v}', not in [0, 1]")
  endif()
endfunction()

math(EXPR last "${n} - 1")
set(partly_tracked 0)
foreach(i RANGE ${last})
  string(JSON method GET "${js}" results ${i} method)
  string(JSON pol GET "${js}" results ${i} polarity)
  set(row "row ${i} (${method} ${pol})")
  string(JSON t GET "${js}" results ${i} trials)
  string(JSON st GET "${js}" results ${i} surface trials)
  string(JSON stracked GET "${js}" results ${i} surface tracked)
  if(NOT t EQUAL TRIALS OR NOT st EQUAL TRIALS OR NOT stracked EQUAL TRIALS)
    message(FATAL_ERROR "${row}: trials ${t}, surface trials ${st}, tracked ${stracked}; expected ${TRIALS}")
  endif()
  foreach(k converged diverged bailed_out)
    string(JSON v GET "${js}" results ${i} surface ${k})
    check_fraction("${row} surface.${k}" "${v}")
  endforeach()
  string(JSON sconv GET "${js}" results ${i} surface converged)
  string(REPLACE "~" "not" p "${pol}")
  set(surface_${method}_${p} ${sconv})
  string(JSON ftype TYPE "${js}" results ${i} fiducial)
  if(pol STREQUAL "none")
    if(NOT ftype STREQUAL "NULL")
      message(FATAL_ERROR "${row}: no-interference rows have no fiducial")
    endif()
    continue()
  endif()
  # The fiducial's headline divides by all trials; 'given surface' by the
  # trials whose surface did not diverge (tracked).
  string(JSON ft GET "${js}" results ${i} fiducial trials)
  string(JSON ftracked GET "${js}" results ${i} fiducial tracked)
  string(JSON fconv GET "${js}" results ${i} fiducial converged)
  string(JSON fgiven GET "${js}" results ${i} fiducial converged_given_surface)
  foreach(k converged diverged bailed_out)
    string(JSON v GET "${js}" results ${i} fiducial ${k})
    check_fraction("${row} fiducial.${k}" "${v}")
  endforeach()
  if(NOT ft EQUAL TRIALS OR ftracked GREATER TRIALS OR ftracked LESS 0)
    message(FATAL_ERROR "${row}: fiducial trials ${ft}, tracked ${ftracked}; expected trials ${TRIALS}")
  endif()
  if(ftracked GREATER 0)
    check_fraction("${row} fiducial.converged_given_surface" "${fgiven}")
    if(fconv GREATER fgiven)
      message(FATAL_ERROR "${row}: fiducial converged ${fconv} over all trials > ${fgiven} given the surface")
    endif()
    if(ftracked LESS TRIALS AND fgiven GREATER 0)
      math(EXPR partly_tracked "${partly_tracked} + 1")
      if(NOT fconv LESS fgiven)
        message(FATAL_ERROR "${row}: ${ftracked}/${TRIALS} tracked, yet fiducial converged ${fconv} = ${fgiven} "
                            "given the surface: the headline does not divide by all trials")
      endif()
    endif()
  elseif(NOT fconv EQUAL 0)
    message(FATAL_ERROR "${row}: no fiducial tracked, yet converged ${fconv}")
  endif()
endforeach()

# On baboon.jpg (seed 1) the baseline's surface diverges in 4 and 6 of the 8
# trials (F, ~F), while its fiducial converges in every trial it tracks:
# headline 0.50 and 0.25, 1.00 given the surface. At least one such row must
# have exercised the denominator check above.
if(partly_tracked EQUAL 0)
  message(FATAL_ERROR "no row had both a diverged surface and a converged fiducial: the check did not run")
endif()
# The paper's point at small sigma: the proposed method's surface holds under
# interference, the baseline's does not (baboon.jpg, these settings, seed 1:
# proposed 1.00 on F and ~F, baseline 0.00 on both).
foreach(p F notF)
  if(NOT surface_proposed_${p} GREATER_EQUAL 0.75)
    message(FATAL_ERROR "proposed surface convergence (${p}) ${surface_proposed_${p}} < 0.75")
  endif()
  if(NOT surface_baseline_${p} LESS 0.75)
    message(FATAL_ERROR "baseline surface convergence (${p}) ${surface_baseline_${p}} reached 0.75")
  endif()
endforeach()
message(STATUS "summary.json: ${n} rows of ${TRIALS} trials; surface converged proposed F ${surface_proposed_F} "
               "~F ${surface_proposed_notF}, baseline F ${surface_baseline_F} ~F ${surface_baseline_notF}")
