## Runs one test of cmake/MeltDEMTests.cmake (cmake -P). Variables:
## MODE (diff|fail), COMMAND (list), NPROC, MPIEXEC, WORKDIR,
## diff: EXPECTED, COMPARE, NUMDIFF, NUMDIFF_ARGS;  fail: REGEXES, ABSENT.
file(REMOVE_RECURSE ${WORKDIR})
file(MAKE_DIRECTORY ${WORKDIR})
if(NPROC GREATER 0)
  set(COMMAND ${MPIEXEC} -np ${NPROC} ${COMMAND})
endif()
execute_process(COMMAND ${COMMAND}
  WORKING_DIRECTORY ${WORKDIR}
  OUTPUT_FILE ${WORKDIR}/stdout
  ERROR_FILE ${WORKDIR}/stderr
  RESULT_VARIABLE status)
file(READ ${WORKDIR}/stderr err)

if(MODE STREQUAL "fail")
  file(READ ${WORKDIR}/stdout out)
  if(status EQUAL 0)
    message(FATAL_ERROR "expected a failure, but the run succeeded.\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  if(NOT status MATCHES "^[0-9]+$")
    message(FATAL_ERROR "the run did not exit normally (${status}): a crash, not a clear error.\nstderr:\n${err}")
  endif()
  foreach(regex ${REGEXES})
    if(NOT err MATCHES "${regex}")
      message(FATAL_ERROR "the error output does not match '${regex}':\n${err}")
    endif()
  endforeach()
  foreach(path ${ABSENT})
    if(EXISTS ${WORKDIR}/${path})
      message(FATAL_ERROR "'${path}' was written although the input was refused")
    endif()
  endforeach()
  message(STATUS "refused as expected (exit status ${status}):\n${err}")
  return()
endif()

if(NOT status EQUAL 0)
  file(READ ${WORKDIR}/stdout out)
  message(FATAL_ERROR "the run failed with status ${status}.\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(NOT COMPARE STREQUAL "")
  set(result ${WORKDIR}/${COMPARE})
elseif(EXISTS ${WORKDIR}/output)
  set(result ${WORKDIR}/output)
else()
  set(result ${WORKDIR}/stdout)
endif()
if(NOT EXISTS ${result})
  message(FATAL_ERROR "the run did not write ${result}")
endif()
separate_arguments(args UNIX_COMMAND "${NUMDIFF_ARGS}")
execute_process(COMMAND ${NUMDIFF} -q ${args} -s " \t\n:<>=,;" ${EXPECTED} ${result}
  RESULT_VARIABLE diff_status)
if(NOT diff_status EQUAL 0)
  execute_process(COMMAND ${NUMDIFF} ${args} -s " \t\n:<>=,;" ${EXPECTED} ${result}
    OUTPUT_VARIABLE diff_output)
  message(FATAL_ERROR "${result} differs from ${EXPECTED} beyond '${NUMDIFF_ARGS}':\n${diff_output}")
endif()
