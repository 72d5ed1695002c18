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

## A restart with another time step (2e-5 s instead of 1e-5 s) still ends at
## the end time, 0.008 s: the steps left are counted from the checkpoint's
## time, not from the interrupted run's step count (which ended such a run at
## the wrong time). The last statistics row must be at t = 0.008 s, the
## particle count unchanged.
file(WRITE ${WORKDIR}/out/checkpoints/latest "checkpoint_400\n")
string(REPLACE "set time step = 1e-5" "set time step = 2e-5" text "${text}")
file(WRITE ${WORKDIR}/restart_dt.prm "${text}")
execute_process(COMMAND ${MELTDEM} ${WORKDIR}/restart_dt.prm WORKING_DIRECTORY ${WORKDIR}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0 OR NOT out MATCHES "the time step differs from the interrupted run's \\(1e-05 s\\)")
  message(FATAL_ERROR "the restart with another time step failed or did not say so:\n${out}\n${err}")
endif()
file(STRINGS ${WORKDIR}/out/statistics.csv rows)
list(GET rows -1 last)
string(REPLACE "," ";" last "${last}")
list(GET last 0 t_last)
list(GET last 2 dt_last)
list(GET last 3 n_last)
if(NOT (t_last GREATER 0.0079999 AND t_last LESS 0.0080001))
  message(FATAL_ERROR "the restart with another time step ended at t = ${t_last} s, not 0.008 s")
endif()
if(NOT dt_last MATCHES "^2e-05$" OR NOT n_last EQUAL 600)
  message(FATAL_ERROR "last statistics row: dt ${dt_last} (expected 2e-05), ${n_last} particles (expected 600)")
endif()

## A damaged checkpoint (a part cut short) is refused with a message naming
## the checkpoint and the part, and a nonzero exit.
execute_process(COMMAND truncate -s 4000 ${WORKDIR}/out/checkpoints/checkpoint_400/part_0)
file(WRITE ${WORKDIR}/out/checkpoints/latest "checkpoint_400\n")
execute_process(COMMAND ${MELTDEM} ${WORKDIR}/restart.prm WORKING_DIRECTORY ${WORKDIR}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(status EQUAL 0 OR NOT err MATCHES "checkpoint_400': part 0: checkpoint: truncated particle data")
  message(FATAL_ERROR "a truncated checkpoint part was not refused (status ${status}):\n${err}")
endif()
