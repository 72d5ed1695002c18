## `meltdem --print-parameters` prints a complete parameter file: it must hold
## the documented entries and parse back without error. Variables: MELTDEM,
## WORKDIR.
file(MAKE_DIRECTORY ${WORKDIR})
execute_process(COMMAND ${MELTDEM} --print-parameters
  OUTPUT_FILE ${WORKDIR}/printed.prm RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "--print-parameters failed with ${status}")
endif()
file(READ ${WORKDIR}/printed.prm text)
foreach(entry "set Young's modulus" "set Poisson ratio" "set restitution" "set sliding friction"
              "set rolling resistance" "set Rayleigh fraction" "set type" "subsection wall 0"
              "allowed: [Selection hertz|hertz non-attractive ]" "Hamaker constant"
              "history particle ids" "allowed: [Double")
  string(FIND "${text}" "${entry}" position)
  if(position EQUAL -1)
    message(FATAL_ERROR "--print-parameters lacks '${entry}'")
  endif()
endforeach()
execute_process(COMMAND ${MELTDEM} --print-parameters ${WORKDIR}/printed.prm
  OUTPUT_QUIET ERROR_VARIABLE err RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the printed parameters do not parse back:\n${err}")
endif()
