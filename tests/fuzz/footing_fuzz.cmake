# footing_add_fuzzer(): a libFuzzer target compiled by clang++ (see CMakeLists.txt here).
#
#   footing_add_fuzzer(<name> SOURCES <harness + parser sources> [INCLUDES dirs] [LIBS libs]
#                      SEEDS <dir> [DICT <file>] [MAX_LEN <bytes>] [SECONDS <ctest run>])
#
# Makes build target fuzz_<name> (binary <build>/tests/fuzz/bin/fuzz_<name>), ctest test
# fuzz_<name> (label "fuzz": SECONDS of fuzzing from SEEDS plus the inputs kept in
# tests/fuzz/findings/<name>, which must all pass), and a line in fuzzers.txt for
# scripts/fuzz. Each source becomes one object (shared between fuzzers) with a depfile,
# so edits rebuild what they touch and nothing else.

# A clang++ that builds a libFuzzer binary using <expected> (probe compiled once).
function(footing_fuzz_find_compiler)
  if(FOOTING_FUZZ_CXX)
    message(STATUS "fuzzers: built with ${FOOTING_FUZZ_CXX}")
    return()  # probed before; an empty result is probed again (clang 16 may be installed since)
  endif()
  find_program(FOOTING_FUZZ_CXX_CANDIDATE NAMES clang++-19 clang++-18 clang++-17 clang++-16 clang++ NO_CACHE)
  set(found "")
  if(FOOTING_FUZZ_CXX_CANDIDATE)
    set(dir ${CMAKE_BINARY_DIR}/CMakeFiles/footing_fuzz_probe)
    file(MAKE_DIRECTORY ${dir})
    file(WRITE ${dir}/probe.cpp
      "#include <expected>\n#include <string>\n#include <cstdint>\n#include <cstddef>\n"
      "std::expected<std::string, int> f(int x) { if (x) return std::unexpected(x); return std::string(\"a\"); }\n"
      "extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t n) { auto r = f(int(n)); auto s = r; return s ? 0 : 0; }\n")
    execute_process(COMMAND ${FOOTING_FUZZ_CXX_CANDIDATE} ${FOOTING_FUZZ_STD_FLAGS}
                      -fsanitize=fuzzer,address,undefined ${dir}/probe.cpp -o ${dir}/probe
                    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
    if(rc EQUAL 0)
      set(found ${FOOTING_FUZZ_CXX_CANDIDATE})
    else()
      string(SUBSTRING "${err}" 0 300 err)
      message(STATUS "fuzzers: ${FOOTING_FUZZ_CXX_CANDIDATE} cannot build a libFuzzer target with <expected> "
                     "(clang 16+ and libclang-rt-16-dev are needed): ${err}")
    endif()
  endif()
  if(found)
    message(STATUS "fuzzers: built with ${found}")
  else()
    message(STATUS "fuzzers: skipped (no clang++ 16+ with libFuzzer; scripts/setup installs clang-16)")
  endif()
  set(FOOTING_FUZZ_CXX "${found}" CACHE STRING "clang++ used for the libFuzzer targets (empty: none)" FORCE)
endfunction()

# libstdc++ 12 guards <expected> with __cpp_concepts >= 202002L; clang 16 implements what
# that stands for (P0848) but still reports 201907L, so the macro is raised to match.
set(FOOTING_FUZZ_STD_FLAGS -std=c++2b -U__cpp_concepts -D__cpp_concepts=202002L)
set(FOOTING_FUZZ_CFLAGS ${FOOTING_FUZZ_STD_FLAGS} -O1 -g -fno-omit-frame-pointer
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -Wall -Wextra -DFOOTING_FUZZING=1)
if(FOOTING_WERROR)
  list(APPEND FOOTING_FUZZ_CFLAGS -Werror)
endif()
footing_fuzz_find_compiler()
# Symbolised stacks in findings (any llvm-symbolizer reads clang 16's DWARF).
find_program(FOOTING_FUZZ_SYMBOLIZER NAMES llvm-symbolizer-16 llvm-symbolizer)
set_property(GLOBAL PROPERTY FOOTING_FUZZ_MANIFEST "")

function(footing_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SEEDS;DICT;MAX_LEN;SECONDS" "SOURCES;INCLUDES;LIBS" ${ARGN})
  if(NOT ARG_MAX_LEN)
    set(ARG_MAX_LEN 4096)
  endif()
  if(NOT ARG_SECONDS)
    set(ARG_SECONDS 4)
  endif()
  foreach(s IN LISTS ARG_SOURCES)
    if(NOT EXISTS ${s})
      message(WARNING "fuzzer ${name} skipped: ${s} does not exist (moved? see tests/fuzz/CMakeLists.txt)")
      return()
    endif()
  endforeach()
  set(incs "")
  foreach(d IN LISTS ARG_INCLUDES)
    list(APPEND incs -I${d})
  endforeach()
  set(launcher "")
  if(FOOTING_CCACHE)
    set(launcher ${FOOTING_CCACHE})
  endif()
  set(objs "")
  foreach(s IN LISTS ARG_SOURCES)
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${s})
    string(REGEX REPLACE "[/.]" "_" key "${rel}")
    # A source used by two fuzzers is compiled once, with the first one's include list.
    set(obj ${CMAKE_CURRENT_BINARY_DIR}/obj/${key}.o)
    get_property(done GLOBAL PROPERTY FOOTING_FUZZ_OBJ_${key})
    if(NOT done)
      set_property(GLOBAL PROPERTY FOOTING_FUZZ_OBJ_${key} TRUE)
      add_custom_command(OUTPUT ${obj}
        COMMAND ${launcher} ${FOOTING_FUZZ_CXX} ${FOOTING_FUZZ_CFLAGS} ${incs} -MD -MF ${obj}.d -c ${s} -o ${obj}
        DEPENDS ${s}
        DEPFILE ${obj}.d
        COMMENT "clang++ (fuzz) ${rel}"
        VERBATIM)
    endif()
    list(APPEND objs ${obj})
  endforeach()
  set(bin ${CMAKE_CURRENT_BINARY_DIR}/bin/fuzz_${name})  # not beside the target of the same name
  add_custom_command(OUTPUT ${bin}
    COMMAND ${FOOTING_FUZZ_CXX} -fsanitize=fuzzer,address,undefined ${objs} ${ARG_LIBS} -o ${bin}
    DEPENDS ${objs}
    COMMENT "clang++ (fuzz) linking fuzz_${name}"
    VERBATIM)
  add_custom_target(fuzz_${name} ALL DEPENDS ${bin})
  if(NOT TARGET fuzzers)
    add_custom_target(fuzzers)
  endif()
  add_dependencies(fuzzers fuzz_${name})

  set(findings ${CMAKE_CURRENT_SOURCE_DIR}/findings/${name})
  add_test(NAME fuzz_${name}
    COMMAND ${CMAKE_COMMAND} -DFUZZER=${bin} -DSEEDS=${ARG_SEEDS} -DDICT=${ARG_DICT} -DMAX_LEN=${ARG_MAX_LEN}
      -DFINDINGS=${findings} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/ctest_${name} -DSECONDS=${ARG_SECONDS}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz_${name} PROPERTIES LABELS "fuzz" TIMEOUT 120)
  if(FOOTING_FUZZ_SYMBOLIZER)
    set_tests_properties(fuzz_${name} PROPERTIES ENVIRONMENT ASAN_SYMBOLIZER_PATH=${FOOTING_FUZZ_SYMBOLIZER})
  endif()
  set_property(GLOBAL APPEND PROPERTY FOOTING_FUZZ_MANIFEST
    "${name}|${bin}|${ARG_SEEDS}|${ARG_DICT}|${ARG_MAX_LEN}|${findings}")
endfunction()

# fuzzers.txt: one line per fuzzer (name, binary, seeds, dictionary, max_len, findings),
# separated by '|' (fields may be empty), read by scripts/fuzz.
function(footing_fuzz_manifest)
  get_property(lines GLOBAL PROPERTY FOOTING_FUZZ_MANIFEST)
  string(REPLACE ";" "\n" text "${lines}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzzers.txt "${text}\n")
endfunction()
