## Restart through the application: run tests/app/restart_scene.prm to the
## end (checkpoints every 2 ms), keep its outputs, point 'latest' at the
## checkpoint of 4 ms, rerun with 'restart = true' and require the same
## statistics.csv and history.csv, bit for bit (numdiff -a 0 -r 0).
## Variables: MELTDEM, SOURCE, WORKDIR, NUMDIFF.
file(REMOVE_RECURSE ${WORKDIR})
file(MAKE_DIRECTORY ${WORKDIR})
execute_process(COMMAND ${MELTDEM} ${SOURCE}/restart_scene.prm WORKING_DIRECTORY ${WORKDIR}
  RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the first run failed:\n${err}")
endif()
foreach(f statistics.csv history.csv)
  file(COPY ${WORKDIR}/out/${f} DESTINATION ${WORKDIR}/uninterrupted)
endforeach()
if(NOT EXISTS ${WORKDIR}/out/checkpoints/checkpoint_400)
  message(FATAL_ERROR "no checkpoint at step 400 (t = 4 ms)")
endif()
file(WRITE ${WORKDIR}/out/checkpoints/latest "checkpoint_400\n")
file(READ ${SOURCE}/restart_scene.prm text)
string(REPLACE "set keep     = 5" "set keep     = 5\n  set restart  = true" text "${text}")
file(WRITE ${WORKDIR}/restart.prm "${text}")
execute_process(COMMAND ${MELTDEM} ${WORKDIR}/restart.prm WORKING_DIRECTORY ${WORKDIR}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the restarted run failed:\n${out}\n${err}")
endif()
if(NOT out MATCHES "restarted from")
  message(FATAL_ERROR "the second run did not restart:\n${out}")
endif()
foreach(f statistics.csv history.csv)
  execute_process(COMMAND ${NUMDIFF} -q -a 0 -r 0 -s " \t\n:<>=,;" ${WORKDIR}/uninterrupted/${f} ${WORKDIR}/out/${f}
    RESULT_VARIABLE diff_status)
  if(NOT diff_status EQUAL 0)
    execute_process(COMMAND ${NUMDIFF} -a 0 -r 0 -s " \t\n:<>=,;" ${WORKDIR}/uninterrupted/${f} ${WORKDIR}/out/${f}
      OUTPUT_VARIABLE d)
    message(FATAL_ERROR "${f} of the restarted run differs:\n${d}")
  endif()
endforeach()

## A damaged checkpoint (a part cut short) is refused with a message naming
## the checkpoint and the part, and a nonzero exit.
execute_process(COMMAND truncate -s 4000 ${WORKDIR}/out/checkpoints/checkpoint_400/part_0)
file(WRITE ${WORKDIR}/out/checkpoints/latest "checkpoint_400\n")
execute_process(COMMAND ${MELTDEM} ${WORKDIR}/restart.prm WORKING_DIRECTORY ${WORKDIR}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(status EQUAL 0 OR NOT err MATCHES "checkpoint_400': part 0: checkpoint: truncated particle data")
  message(FATAL_ERROR "a truncated checkpoint part was not refused (status ${status}):\n${err}")
endif()
