## Restart of a scene on a mesh (flow, two phase) through the application:
## run PRM to the end with its checkpoints, again without checkpoints, then
## from its first checkpoint; the files FILES (in the output directory
## 'out') must be the same bit for bit in all three. On NPROC = 2 ranks the
## 2-rank checkpoint is also restarted on one rank and must agree within
## -r 1e-6 -a 1e-12. A checkpoint of another scene kind, dimension or
## degree, or with a damaged mesh file, is refused with exit status 2,
## nothing of the run overwritten.
## Variables: MELTDEM, PRM, WORKDIR, NUMDIFF, MPIEXEC, NPROC, FILES, KIND,
## DEGREE_KEY.
file(REMOVE_RECURSE ${WORKDIR})
file(MAKE_DIRECTORY ${WORKDIR})
set(SERIAL ${MELTDEM})
if(NPROC GREATER 1)
  set(MELTDEM ${MPIEXEC} -np ${NPROC} ${MELTDEM})
endif()
string(REPLACE "," ";" FILES "${FILES}")
set(separators " \t\n,")

function(run_scene prm)
  execute_process(COMMAND ${ARGN} ${prm} WORKING_DIRECTORY ${WORKDIR}
    RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(run_status ${status} PARENT_SCOPE)
  set(run_out "${out}" PARENT_SCOPE)
  set(run_err "${err}" PARENT_SCOPE)
endfunction()

function(compare a b tolerance what)
  foreach(f ${FILES})
    execute_process(COMMAND ${NUMDIFF} -q ${tolerance} -s ${separators} ${a}/${f} ${b}/${f}
      RESULT_VARIABLE diff_status)
    if(NOT diff_status EQUAL 0)
      execute_process(COMMAND ${NUMDIFF} ${tolerance} -s ${separators} ${a}/${f} ${b}/${f}
        OUTPUT_VARIABLE d)
      message(FATAL_ERROR "${f}: ${what}\n${d}")
    endif()
  endforeach()
endfunction()

file(READ ${PRM} text)
file(WRITE ${WORKDIR}/run.prm "${text}")
string(REGEX REPLACE "set interval = [0-9.e-]+" "set interval = 0" plain "${text}")
string(REPLACE "set directory         = out" "set directory         = out_plain" plain "${plain}")
file(WRITE ${WORKDIR}/plain.prm "${plain}")
string(REPLACE "set keep     = 5" "set keep     = 5\n  set restart  = true" restart "${text}")
file(WRITE ${WORKDIR}/restart.prm "${restart}")

run_scene(${WORKDIR}/run.prm ${MELTDEM})
if(NOT run_status EQUAL 0)
  message(FATAL_ERROR "the run failed:\n${run_out}\n${run_err}")
endif()
file(COPY ${WORKDIR}/out/ DESTINATION ${WORKDIR}/uninterrupted)
run_scene(${WORKDIR}/plain.prm ${MELTDEM})
if(NOT run_status EQUAL 0 OR EXISTS ${WORKDIR}/out_plain/checkpoints)
  message(FATAL_ERROR "the run without checkpoints failed or wrote some:\n${run_err}")
endif()
compare(${WORKDIR}/uninterrupted ${WORKDIR}/out_plain "-a;0;-r;0"
  "the run without checkpoints differs from the run with them")

# the first checkpoint
file(GLOB checkpoints RELATIVE ${WORKDIR}/out/checkpoints ${WORKDIR}/out/checkpoints/checkpoint_*)
set(first "")
set(first_step 1000000000)
foreach(c ${checkpoints})
  string(REGEX REPLACE "checkpoint_" "" step "${c}")
  if(step LESS first_step)
    set(first_step ${step})
    set(first ${c})
  endif()
endforeach()
if(first STREQUAL "")
  message(FATAL_ERROR "the run wrote no checkpoint")
endif()
file(WRITE ${WORKDIR}/out/checkpoints/latest "${first}\n")
run_scene(${WORKDIR}/restart.prm ${MELTDEM})
if(NOT run_status EQUAL 0 OR NOT run_out MATCHES "restarted from")
  message(FATAL_ERROR "the restart failed or did not restart:\n${run_out}\n${run_err}")
endif()
compare(${WORKDIR}/uninterrupted ${WORKDIR}/out "-a;0;-r;0"
  "the run restarted from ${first} differs from the uninterrupted run")

if(NPROC GREATER 1)
  file(REMOVE_RECURSE ${WORKDIR}/out)
  file(COPY ${WORKDIR}/uninterrupted/ DESTINATION ${WORKDIR}/out)
  file(WRITE ${WORKDIR}/out/checkpoints/latest "${first}\n")
  run_scene(${WORKDIR}/restart.prm ${SERIAL})
  if(NOT run_status EQUAL 0)
    message(FATAL_ERROR "the restart on one rank failed:\n${run_out}\n${run_err}")
  endif()
  compare(${WORKDIR}/uninterrupted ${WORKDIR}/out "-r;1e-6;-a;1e-12"
    "the ${NPROC}-rank checkpoint restarted on one rank deviates")
endif()

# refused checkpoints: each edit of the header or a mesh file, exit 2,
# statistics.csv untouched
set(header ${WORKDIR}/out/checkpoints/${first}/header)
foreach(damage kind dim degree mesh)
  file(REMOVE_RECURSE ${WORKDIR}/out)
  file(COPY ${WORKDIR}/uninterrupted/ DESTINATION ${WORKDIR}/out)
  file(WRITE ${WORKDIR}/out/checkpoints/latest "${first}\n")
  file(READ ${header} h)
  if(damage STREQUAL "kind")
    string(REPLACE "kind ${KIND}" "kind dem" h "${h}")
    set(expected "written by a 'dem' scene")
  elseif(damage STREQUAL "dim")
    string(REPLACE "dim 2" "dim 3" h "${h}")
    set(expected "written by a 3D run")
  elseif(damage STREQUAL "degree")
    string(REGEX REPLACE "set ${DEGREE_KEY} ([0-9]+)" "set ${DEGREE_KEY} 7" h "${h}")
    set(expected "degree 7")
  else()
    execute_process(COMMAND truncate -s 100 ${WORKDIR}/out/checkpoints/${first}/mesh_fixed.data)
    set(expected "file 'mesh_fixed.data' has 100 bytes")
  endif()
  file(WRITE ${header} "${h}")
  file(MD5 ${WORKDIR}/out/statistics.csv before)
  run_scene(${WORKDIR}/restart.prm ${MELTDEM})
  file(MD5 ${WORKDIR}/out/statistics.csv after)
  if(NOT run_status EQUAL 2 OR NOT run_err MATCHES "${expected}")
    message(FATAL_ERROR "a checkpoint with a changed ${damage} was not refused with exit status 2 (status ${run_status}):\n${run_err}")
  endif()
  if(NOT before STREQUAL after)
    message(FATAL_ERROR "the refused restart (${damage}) changed statistics.csv")
  endif()
endforeach()
