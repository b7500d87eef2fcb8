# One fuzzer's ctest run (tests/fuzz/footing_fuzz.cmake):
#   cmake -DFUZZER=<bin> -DSEEDS=<dir> [-DDICT=<file>] -DMAX_LEN=<n> -DFINDINGS=<dir>
#         -DWORK=<dir> -DSECONDS=<s> -P run_fuzzer.cmake
# First every kept finding (tests/fuzz/findings/<name>/*) must run clean: they are the
# regression inputs of bugs found before. Then RUNS inputs (at most SECONDS) of fuzzing from the seed corpus,
# into a fresh corpus (so the suite's run time stays flat; scripts/fuzz keeps its corpus).
file(GLOB findings ${FINDINGS}/*)
foreach(f IN LISTS findings)
  execute_process(COMMAND ${FUZZER} -runs=1 ${f} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(SEND_ERROR "finding ${f} still fails:\n${err}")
    set(failed TRUE)
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "kept findings fail (tests/fuzz/findings, docs/reliability.md)")
endif()

if(NOT DEFINED RUNS)
  set(RUNS 20000)
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus)
set(dict_arg "")
if(DICT)
  set(dict_arg -dict=${DICT})
endif()
execute_process(
  # A fixed seed and a run count: the suite's fuzzing is the same sequence of inputs on
  # every machine, so a red run is reproducible and CI cannot turn red by luck; the time
  # cap only shortens that sequence on a loaded machine. Long runs (scripts/fuzz) explore.
  COMMAND ${FUZZER} -seed=1 -runs=${RUNS} -max_total_time=${SECONDS} -max_len=${MAX_LEN} -timeout=10
    -print_final_stats=1
    ${dict_arg} -artifact_prefix=${WORK}/ ${WORK}/corpus ${SEEDS}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(GLOB crashes ${WORK}/crash-* ${WORK}/leak-* ${WORK}/oom-* ${WORK}/timeout-*)
  message(FATAL_ERROR "fuzzer failed (${rc}); the input is ${crashes}")
endif()
