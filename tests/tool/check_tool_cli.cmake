# cmake -DPROGRAM=path -DNAME=name [-DEMULATOR=qemu] -P check_tool_cli.cmake
# The command-line contract every program keeps (docs/tools.md): --help exits 0 and
# prints "usage: NAME" on standard output; an unknown option exits 2, prints nothing on
# standard output and names the program and the option on standard error.
execute_process(COMMAND ${EMULATOR} ${PROGRAM} --help
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "${NAME} --help: exit status ${rc}, expected 0\n${err}")
endif()
if(NOT out MATCHES "^usage: ${NAME}[ \n]")
  message(FATAL_ERROR "${NAME} --help: output does not start with 'usage: ${NAME}':\n${out}")
endif()
if(NOT out MATCHES "Exit status: ")
  message(FATAL_ERROR "${NAME} --help: no exit statuses in the help:\n${out}")
endif()

execute_process(COMMAND ${EMULATOR} ${PROGRAM} --no-such-option
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "2")
  message(FATAL_ERROR "${NAME} --no-such-option: exit status ${rc}, expected 2\n${out}${err}")
endif()
if(NOT out STREQUAL "")
  message(FATAL_ERROR "${NAME} --no-such-option: wrote to standard output:\n${out}")
endif()
if(NOT err MATCHES "^${NAME}: [^\n]*--no-such-option")
  message(FATAL_ERROR "${NAME} --no-such-option: standard error does not name the program and the option:\n${err}")
endif()
message(STATUS "${NAME}: --help and an unknown option behave")
