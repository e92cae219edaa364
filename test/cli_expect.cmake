# expect_error(PROGRAM expected ARGS...): PROGRAM ARGS must fail with exactly
# one stderr line matching the regex `expected`.
function(expect_error program expected)
  execute_process(COMMAND ${program} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(STRIP "${err}" err)
  string(REGEX MATCHALL "\n" newlines "${err}")
  list(LENGTH newlines extra_lines)
  if(rc EQUAL 0 OR NOT extra_lines EQUAL 0 OR NOT err MATCHES "${expected}")
    message(FATAL_ERROR "${program} ${ARGN}: rc=${rc}, stderr='${err}', wanted one line matching '${expected}'")
  endif()
  message(STATUS "ok: ${err}")
endfunction()
