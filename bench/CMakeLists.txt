# The benchmark programs (docs/performance.md says how each is run):
#   bench_dynamics (and bench_dynamics_native with GAITSTUDIO_BENCH_NATIVE): the engine's
#     dynamics against KDL on the same chain, side by side. The KDL library is the
#     distribution's build in both; only our code changes between the two programs;
#   bench_gait: one evaluation of the gait problem (plain, exact gradients, forward
#     differences), the paper solve, and the cold-start grid with and without the solver's
#     feasibility phases;
#   bench_sweep: the 16-speed sweep and the design maps with --jobs 1 against --jobs 2;
#   bench_long_run: repeated solves and sweeps, for memory growth (issue #5; not a
#     Google Benchmark program).
find_package(benchmark REQUIRED)
if(NOT TARGET gaitstudio_kdl_oracle)
  message(WARNING "bench/ needs the KDL oracle from tests/ (GAITSTUDIO_BUILD_TESTS=ON); no benchmarks built")
  return()
endif()

set(GAITSTUDIO_BENCH_DEFS GAITSTUDIO_SPEJBL_URDF="${GAITSTUDIO_MODELS_DIR}/spejbl/spejbl.urdf")

# gaitstudio_bench(<name> <engine target> <flags>): bench_dynamics.cpp against one engine
# build; <flags> is only reported in the benchmark header.
function(gaitstudio_bench name engine flags)
  add_executable(${name} bench_dynamics.cpp)
  target_link_libraries(${name} PRIVATE ${engine} gaitstudio_kdl_oracle benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE ${GAITSTUDIO_BENCH_DEFS} GAITSTUDIO_BENCH_FLAGS="${flags}")
  gaitstudio_warnings(${name})
endfunction()

string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}}" _bench_flags)
gaitstudio_bench(bench_dynamics gaitstudio_engine "${_bench_flags}")

if(GAITSTUDIO_BENCH_NATIVE)
  # gaitstudio_engine_native is the same engine built with -march=native (engine/CMakeLists.txt).
  gaitstudio_bench(bench_dynamics_native gaitstudio_engine_native "${_bench_flags} -march=native")
  gaitstudio_native_warning_workaround(bench_dynamics_native)
endif()

# The gait problem's evaluation: plain, exact gradients, forward differences (issue #3
# targets); the paper solve; the cold-start grid (issue #14).
add_executable(bench_gait bench_gait.cpp)
target_link_libraries(bench_gait PRIVATE gaitstudio_engine benchmark::benchmark)
target_include_directories(bench_gait PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_gait PRIVATE ${GAITSTUDIO_BENCH_DEFS})
gaitstudio_warnings(bench_gait)

# The speed sweep (issue #3): 16 speeds, --jobs 1 against --jobs 2.
add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE gaitstudio_engine benchmark::benchmark)
target_compile_definitions(bench_sweep PRIVATE
  GAITSTUDIO_PAPER_STUDY="${PROJECT_SOURCE_DIR}/resources/studies/spejbl-paper.json")
gaitstudio_warnings(bench_sweep)

# Long runs in one process (issue #5): N consecutive solves and speed sweeps with resident
# memory and heap in use sampled; the full-size counterpart of tests/test_long_run.cpp, to run
# under valgrind and heaptrack (docs/performance.md and docs/performance-history.md, "Long runs").
add_executable(bench_long_run long_run.cpp)
target_link_libraries(bench_long_run PRIVATE gaitstudio_engine)
target_include_directories(bench_long_run PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_long_run PRIVATE
  GAITSTUDIO_PAPER_STUDY="${PROJECT_SOURCE_DIR}/resources/studies/spejbl-paper.json")
gaitstudio_warnings(bench_long_run)
