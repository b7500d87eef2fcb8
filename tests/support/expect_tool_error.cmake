# A tool given a crafted bad input must exit with EXIT (default 1) and say EXPECT (a
# regular expression, "@FILE@" = the input's path) on standard error, naming the file.
#   cmake -DTOOL=... [-DEMULATOR=a;b] -DINPUT_FILE=... -DINPUT_TEXT=... ("\n" = line end)
#         -DARGS=a;@FILE@;b -DEXPECT=regex [-DEXIT=1] -P expect_tool_error.cmake
if(NOT DEFINED EXIT)
  set(EXIT 1)
endif()
string(REPLACE "\\n" "\n" text "${INPUT_TEXT}")
file(WRITE "${INPUT_FILE}" "${text}")
string(REPLACE "@FILE@" "${INPUT_FILE}" args "${ARGS}")
string(REPLACE "@FILE@" "${INPUT_FILE}" expect "${EXPECT}")
execute_process(COMMAND ${EMULATOR} ${TOOL} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 60)
file(REMOVE "${INPUT_FILE}")
if(NOT rc STREQUAL "${EXIT}")
  message(FATAL_ERROR "exit status ${rc}, expected ${EXIT}\nstdout: ${out}\nstderr: ${err}")
endif()
string(FIND "${err}" "${expect}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "standard error does not contain '${expect}':\n${err}")
endif()
