# cmake -DAPP=<exe> -DARGS=<a,b> -DEXPECTED=<code> -P expect_exit_code.cmake
string(REPLACE "," ";" ARGS "${ARGS}") # arguments come comma-separated
execute_process(COMMAND ${APP} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT "${rc}" STREQUAL "${EXPECTED}")
  message(FATAL_ERROR "${APP} ${ARGS}: exit code ${rc}, expected ${EXPECTED}")
endif()
