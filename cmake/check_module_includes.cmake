## Refuses an include of a module from a module below it (cmake -P).
## Variables: SOURCE_DIR, MODULES (comma list), DEPENDS_<module> (comma list).
string(REPLACE "," ";" MODULES "${MODULES}")
set(_errors "")
foreach(_module ${MODULES})
  string(REPLACE "," ";" _allowed "${DEPENDS_${_module}}")
  list(APPEND _allowed ${_module})
  file(GLOB _files ${SOURCE_DIR}/source/${_module}/*.cc ${SOURCE_DIR}/source/${_module}/*.h
                   ${SOURCE_DIR}/include/meltdem/${_module}/*.h)
  foreach(_file ${_files})
    file(STRINGS ${_file} _lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]meltdem/")
    foreach(_line ${_lines})
      string(REGEX REPLACE ".*meltdem/([a-z_]+)/.*" "\\1" _used "${_line}")
      list(FIND _allowed ${_used} _found)
      if(_found EQUAL -1)
        file(RELATIVE_PATH _rel ${SOURCE_DIR} ${_file})
        string(APPEND _errors "  ${_rel}: ${_line} (module '${_module}' may include: ${_allowed})\n")
      endif()
    endforeach()
  endforeach()
endforeach()
if(NOT _errors STREQUAL "")
  message(FATAL_ERROR "A module includes a module above it or beside it:\n${_errors}"
    "Move the shared piece down (core/ for types both sides use) or the "
    "including code up (coupling/, applications/); see doc/architecture.md.")
endif()
