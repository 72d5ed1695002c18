## Output-diff and input-error tests in the deal.II naming convention.
##
## In a test directory, each <name>[.mpirun=N].output is a test: the program
## is <name>.cc (built here, linked to meltdem) or <name>.prm (run by the
## meltdem application), run in a fresh directory (under mpirun -np N for
## .mpirun=N); its file `output` (a .cc test writes it), or the file named in
## a "compare: FILE" line of the .prm, or else its standard output, is
## compared with the .output file by numdiff. The tolerances are stated in
## the test source in a line "numdiff: ARGS" (default -a 1e-10 -r 1e-8).
##
## Each <name>.prm with a line "# expect-error: REGEX" and no .output is an
## input-error test: the run must exit with a nonzero status, its error
## output must match every expect-error regex, and every path named in a
## "# must-not-exist: PATH" line must be absent afterwards. A line
## "# expect-error-mpirun: N" adds the same test under mpirun -np N
## (<name>.mpirun=N): every rank must find the error, so that it is reported
## once and not by one rank aborting the others.

set(MELTDEM_TEST_RUNNER ${CMAKE_SOURCE_DIR}/cmake/run_test.cmake)
find_program(NUMDIFF_EXECUTABLE numdiff REQUIRED)

function(_meltdem_read_directive file key result)
  file(STRINGS ${file} _lines REGEX "${key}:")
  set(_values)
  foreach(_line ${_lines})
    string(REGEX REPLACE "^.*${key}:[ ]*" "" _value "${_line}")
    string(STRIP "${_value}" _value)
    list(APPEND _values "${_value}")
  endforeach()
  set(${result} "${_values}" PARENT_SCOPE)
endfunction()

# MPI environment, time limit and (under mpirun) processor count of a test
function(_meltdem_test_properties test nproc timeout)
  set_tests_properties(${test} PROPERTIES
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
    TIMEOUT ${timeout})
  if(nproc GREATER 1)
    set_tests_properties(${test} PROPERTIES PROCESSORS ${nproc})
  endif()
endfunction()

function(meltdem_pickup_tests directory group)
  file(GLOB _outputs ${directory}/*.output)
  foreach(_output ${_outputs})
    get_filename_component(_file ${_output} NAME)
    string(REGEX REPLACE "\\.output$" "" _base ${_file})
    set(_nproc 0)
    set(_name ${_base})
    if(_base MATCHES "\\.mpirun=([0-9]+)$")
      set(_nproc ${CMAKE_MATCH_1})
      string(REGEX REPLACE "\\.mpirun=[0-9]+$" "" _name ${_base})
    endif()
    set(_compare "")
    if(EXISTS ${directory}/${_name}.cc)
      set(_source ${directory}/${_name}.cc)
      set(_target test.${group}.${_name})
      if(NOT TARGET ${_target})
        add_executable(${_target} ${_source})
        target_link_libraries(${_target} meltdem)
        DEAL_II_SETUP_TARGET(${_target})
      endif()
      set(_command $<TARGET_FILE:${_target}>)
    elseif(EXISTS ${directory}/${_name}.prm)
      set(_source ${directory}/${_name}.prm)
      set(_command $<TARGET_FILE:meltdem_app> ${_source})
      _meltdem_read_directive(${_source} "compare" _compare)
    else()
      message(FATAL_ERROR "${_output}: no ${_name}.cc or ${_name}.prm beside it")
    endif()
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_source})
    _meltdem_read_directive(${_source} "numdiff" _numdiff)
    if(_numdiff STREQUAL "")
      set(_numdiff "-a 1e-10 -r 1e-8")
    endif()
    set(_test ${group}/${_base})
    add_test(NAME ${_test}
      COMMAND ${CMAKE_COMMAND}
        -DMODE=diff
        "-DCOMMAND=${_command}"
        -DNPROC=${_nproc}
        -DMPIEXEC=${DEAL_II_MPIEXEC}
        -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/${group}/${_base}
        -DEXPECTED=${_output}
        "-DCOMPARE=${_compare}"
        "-DNUMDIFF=${NUMDIFF_EXECUTABLE}"
        "-DNUMDIFF_ARGS=${_numdiff}"
        -P ${MELTDEM_TEST_RUNNER})
    _meltdem_test_properties(${_test} ${_nproc} 900)
  endforeach()

  file(GLOB _prms ${directory}/*.prm)
  foreach(_prm ${_prms})
    get_filename_component(_name ${_prm} NAME_WE)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_prm})
    _meltdem_read_directive(${_prm} "expect-error" _regexes)
    if(_regexes STREQUAL "" OR EXISTS ${directory}/${_name}.output)
      continue()
    endif()
    _meltdem_read_directive(${_prm} "must-not-exist" _absent)
    _meltdem_read_directive(${_prm} "expect-error-mpirun" _ranks)
    foreach(_nproc 0 ${_ranks})
      set(_test ${group}/${_name})
      if(_nproc GREATER 0)
        set(_test ${_test}.mpirun=${_nproc})
      endif()
      add_test(NAME ${_test}
        COMMAND ${CMAKE_COMMAND}
          -DMODE=fail
          "-DCOMMAND=$<TARGET_FILE:meltdem_app>;${_prm}"
          -DNPROC=${_nproc}
          -DMPIEXEC=${DEAL_II_MPIEXEC}
          -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/${_test}
          "-DREGEXES=${_regexes}"
          "-DABSENT=${_absent}"
          -P ${MELTDEM_TEST_RUNNER})
      _meltdem_test_properties(${_test} ${_nproc} 120)
    endforeach()
  endforeach()
endfunction()
