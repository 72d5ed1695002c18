## A parameter file that includes itself, or two that include each other,
## stop with exit status 2 and a message naming the cycle (deal.II's parser
## would recurse until the stack overflows); an include that ends is read.
## Include paths are relative to the working directory, as deal.II reads
## them, so the files are written into WORKDIR. Variables: MELTDEM, WORKDIR.
file(REMOVE_RECURSE ${WORKDIR})
file(MAKE_DIRECTORY ${WORKDIR})
file(WRITE ${WORKDIR}/self.prm "include self.prm\n")
file(WRITE ${WORKDIR}/a.prm "# the first of two\ninclude b.prm\n")
file(WRITE ${WORKDIR}/b.prm "include a.prm\n")
file(WRITE ${WORKDIR}/ends.prm "include leaf.prm\n")
file(WRITE ${WORKDIR}/leaf.prm "subsection Time\n  set end time = 1e-3\nend\n")
foreach(_case "self.prm;self.prm -> self.prm" "a.prm;a.prm -> b.prm -> a.prm")
  list(GET _case 0 _file)
  list(GET _case 1 _cycle)
  foreach(_args "${_file}" "--print-parameters;${_file}")
    execute_process(COMMAND ${MELTDEM} ${_args} WORKING_DIRECTORY ${WORKDIR}
      OUTPUT_QUIET ERROR_VARIABLE err RESULT_VARIABLE status)
    if(NOT status EQUAL 2)
      message(FATAL_ERROR "'meltdem ${_args}' ended with ${status}, not 2:\n${err}")
    endif()
    string(FIND "${err}" "closes a cycle of includes (${_cycle})" position)
    if(position EQUAL -1)
      message(FATAL_ERROR "'meltdem ${_args}' does not name the cycle ${_cycle}:\n${err}")
    endif()
  endforeach()
endforeach()
execute_process(COMMAND ${MELTDEM} --print-parameters ends.prm
  WORKING_DIRECTORY ${WORKDIR} OUTPUT_VARIABLE out ERROR_VARIABLE err
  RESULT_VARIABLE status)
string(FIND "${out}" "set end time" position)
if(NOT status EQUAL 0 OR position EQUAL -1)
  message(FATAL_ERROR "an include that ends was not read (${status}):\n${err}")
endif()
