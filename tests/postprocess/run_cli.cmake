# Runs sinter-post once and checks its exit status, standard error and output files.
#   cmake -DEXE=... -DARGS=a|b|c [-DFAIL=1] [-DSTDERR=regex] [-DSTDOUT=regex]
#         [-DFILE=path -DFILE_REGEX=regex] -P run_cli.cmake
# ARGS are separated by '|' (ctest would split ';').
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND ${EXE} ${args} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "exit status ${status}\nstdout:\n${out}\nstderr:\n${err}")
if(FAIL AND status EQUAL 0)
  message(FATAL_ERROR "expected a non-zero exit status")
elseif(NOT FAIL AND NOT status EQUAL 0)
  message(FATAL_ERROR "expected exit status 0")
endif()
if(DEFINED STDERR AND NOT err MATCHES "${STDERR}")
  message(FATAL_ERROR "standard error does not match: ${STDERR}")
endif()
if(DEFINED STDOUT AND NOT out MATCHES "${STDOUT}")
  message(FATAL_ERROR "standard output does not match: ${STDOUT}")
endif()
if(DEFINED FILE)
  file(READ "${FILE}" content)
  if(NOT content MATCHES "${FILE_REGEX}")
    message(FATAL_ERROR "${FILE} does not match: ${FILE_REGEX}\n${content}")
  endif()
endif()
