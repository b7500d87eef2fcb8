# Runs the SCIP parser fuzzer briefly over a seed corpus made from the real captures.
#   cmake -DFUZZER=<bin> -DCONVERT=<hokuyo_capture_to_stream> -DCAPTURES=<dir> -DWORK=<dir>
#         [-DSECONDS=5] -P run_fuzz.cmake
# The captures are records (12-byte header + payload, README in the capture folder); the
# seeds are their payloads concatenated, i.e. the sensor's byte stream.
if(NOT DEFINED SECONDS)
  set(SECONDS 5)
endif()
set(seeds ${WORK}/seeds)
# A fresh corpus each run keeps the suite's run time flat; long runs (docs/hokuyo.md) keep theirs.
file(REMOVE_RECURSE ${WORK}/corpus)
file(MAKE_DIRECTORY ${seeds} ${WORK}/corpus)
foreach(name example_utm_30lx example_uxm_30lx_e example_urg_04lx)
  execute_process(COMMAND ${CONVERT} ${CAPTURES}/${name}.logr ${seeds}/${name}.scip RESULT_VARIABLE crc)
  if(NOT crc EQUAL 0)
    message(FATAL_ERROR "cannot make the seed from ${name}.logr")
  endif()
endforeach()
execute_process(
  COMMAND ${FUZZER} -max_total_time=${SECONDS} -max_len=16384 -print_final_stats=1 ${WORK}/corpus ${seeds}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fuzzer failed (${rc}); crash input is in the working directory")
endif()
