# libFuzzer targets (GAITSTUDIO_FUZZ, the 'fuzz' preset). Each feeds its input through the
# same engine entry point the CLI and the app use. CTest runs each one, label "fuzz", for
# GAITSTUDIO_FUZZ_SECONDS on a copy of its committed corpus (tests/fuzz/corpus/<target>/)
# plus its regression inputs (tests/fuzz/regressions/<target>/), and fails on any crash,
# sanitizer report, leak, timeout or out-of-memory.
set(GAITSTUDIO_FUZZ_SECONDS 45 CACHE STRING "Seconds each fuzz target runs under CTest")
set(GAITSTUDIO_FUZZ_TIMEOUT_S 10 CACHE STRING "libFuzzer -timeout: seconds one input may take")
set(GAITSTUDIO_FUZZ_RSS_MB 2048 CACHE STRING "libFuzzer -rss_limit_mb")

set(GAITSTUDIO_FUZZ_DEFS
  GAITSTUDIO_SPEJBL_URDF="${GAITSTUDIO_MODELS_DIR}/spejbl/spejbl.urdf"
  GAITSTUDIO_MODELS_DIR="${GAITSTUDIO_MODELS_DIR}")

# gaitstudio_fuzz_target(<name> <source>)
function(gaitstudio_fuzz_target name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE gaitstudio_engine)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(${name} PRIVATE ${GAITSTUDIO_FUZZ_DEFS})
  gaitstudio_warnings(${name})

  set(src_corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set(src_regress "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}")
  set(work "${CMAKE_CURRENT_BINARY_DIR}/work/${name}")
  set(dict "${CMAKE_CURRENT_SOURCE_DIR}/dict/${name}.dict")
  set(dict_arg "")
  if(EXISTS "${dict}")
    set(dict_arg "-dict=${dict}")
  endif()
  add_test(NAME fuzz.${name}
    COMMAND ${CMAKE_COMMAND}
      -DFUZZER=$<TARGET_FILE:${name}>
      -DCORPUS=${src_corpus}
      -DREGRESSIONS=${src_regress}
      -DWORK=${work}
      -DSECONDS=${GAITSTUDIO_FUZZ_SECONDS}
      -DTIMEOUT_S=${GAITSTUDIO_FUZZ_TIMEOUT_S}
      -DRSS_MB=${GAITSTUDIO_FUZZ_RSS_MB}
      "-DDICT=${dict_arg}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  math(EXPR ctest_timeout "${GAITSTUDIO_FUZZ_SECONDS} + 300")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${ctest_timeout})
endfunction()

gaitstudio_fuzz_target(fuzz_study fuzz_study.cpp)
gaitstudio_fuzz_target(fuzz_result fuzz_result.cpp)
gaitstudio_fuzz_target(fuzz_urdf fuzz_urdf.cpp)
gaitstudio_fuzz_target(fuzz_mesh fuzz_mesh.cpp)
