# stickies-replay on a fresh recording: a 0.5 s closed-loop run on the
# simulator (its own LCM ports and shm names, so it can run beside other
# loops) with every frame recorded, then `--inputs logged` must reproduce
# both trackers' corners (< 1e-6 px) on every tracked frame that was
# recorded, with the same tracked-frame counts, and at least 90% of the
# tracked frames must be in the recording (the bulk logger can lose 300 KB
# messages when the kernel caps the socket buffer). Then `--inputs
# replayed` must run and report.
# -DSUPERVISOR= -DREPLAY= -DCONFIG= -DOUT=
file(REMOVE_RECURSE ${OUT})
set(sets
  --set run.duration_s=0.5 --set run.out=${OUT}/rec
  --set run.instance=12  # LCM ports 7691-7692 and shm names of its own (util/run_instance.h)
  --set capture.record.enabled=true --set capture.record.every=1)
execute_process(COMMAND ${SUPERVISOR} --config ${CONFIG} ${sets} --no-analyze --log-level warn
                RESULT_VARIABLE rc TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "stickies-supervisor failed (${rc})")
endif()
foreach(f loop.lcmlog frames.lcmlog)
  if(NOT EXISTS ${OUT}/rec/${f})
    message(FATAL_ERROR "the run wrote no ${f}")
  endif()
endforeach()

execute_process(COMMAND ${REPLAY} ${OUT}/rec/loop.lcmlog --frames ${OUT}/rec/frames.lcmlog --inputs logged
                        --fail-above-px 1e-6 --min-present 0.9 --out ${OUT}/logged RESULT_VARIABLE rc OUTPUT_VARIABLE stdout)
message(STATUS "${stdout}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "stickies-replay --inputs logged failed (${rc})")
endif()
file(READ ${OUT}/logged/replay.json js)
string(JSON present GET "${js}" present_fraction)
string(JSON attempted GET "${js}" frames_attempted)
if(attempted LESS 100)
  message(FATAL_ERROR "only ${attempted} tracked frames in the run")
endif()
if(present LESS 0.9)
  message(FATAL_ERROR "only ${present} of the tracked frames are in the recording (need 0.9)")
endif()
foreach(t surface fiducial)
  string(JSON logged GET "${js}" ${t} tracked_logged)
  string(JSON replayed GET "${js}" ${t} tracked_replayed)
  string(JSON compared GET "${js}" ${t} compared)
  string(JSON mismatch GET "${js}" ${t} status_mismatch)
  string(JSON maxd GET "${js}" ${t} max_diff_px)
  if(logged LESS 50 OR NOT logged EQUAL replayed OR NOT compared EQUAL logged OR NOT mismatch EQUAL 0)
    message(FATAL_ERROR "${t}: tracked ${logged} logged / ${replayed} replayed, compared ${compared}, "
                        "${mismatch} status mismatches")
  endif()
  # CMake compares numbers as doubles (1.2e-12 included).
  if(maxd STREQUAL "null" OR maxd GREATER_EQUAL 1e-6)
    message(FATAL_ERROR "${t}: max difference ${maxd} px (limit 1e-6)")
  endif()
  message(STATUS "${t}: ${logged} tracked frames reproduced, max difference ${maxd} px")
endforeach()
file(STRINGS ${OUT}/logged/replay.csv lines)
list(LENGTH lines nlines)
if(nlines LESS 100)
  message(FATAL_ERROR "replay.csv has ${nlines} lines")
endif()

execute_process(COMMAND ${REPLAY} ${OUT}/rec/loop.lcmlog --frames ${OUT}/rec/frames.lcmlog --inputs replayed
                        --set tracking.surface.iterations=4 --out ${OUT}/replayed
                RESULT_VARIABLE rc OUTPUT_VARIABLE stdout)
message(STATUS "${stdout}")
if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT}/replayed/replay.json)
  message(FATAL_ERROR "stickies-replay --inputs replayed failed (${rc})")
endif()

# A log without recorded frames: a clear error, exit 1.
execute_process(COMMAND ${REPLAY} ${OUT}/rec/loop.lcmlog --frames ${OUT}/rec/loop.lcmlog
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(NOT rc EQUAL 1 OR NOT "${err}${out}" MATCHES "STICKIES_FRAME_RECORD.*capture.record.enabled=true")
  message(FATAL_ERROR "no recorded frames: expected exit 1 naming the channel, got ${rc}: ${err}${out}")
endif()
