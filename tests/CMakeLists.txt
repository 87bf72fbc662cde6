find_package(GTest REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(PkgConfig REQUIRED)
# kdl_parser's pkg-config file pulls in ROS packages it does not need; link it by hand.
find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)
find_package(tinyxml2 REQUIRED)
pkg_check_modules(URDFDOM_T REQUIRED IMPORTED_TARGET urdfdom)
include(GoogleTest)

# The independent oracle (KDL from urdfdom directly), shared by the tests and the benchmark.
add_library(gaitstudio_kdl_oracle STATIC kdl_oracle.cpp)
target_include_directories(gaitstudio_kdl_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitstudio_kdl_oracle PUBLIC ${KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES} ${TINYXML_LIBRARY} tinyxml2::tinyxml2 PkgConfig::URDFDOM_T Eigen3::Eigen)
target_include_directories(gaitstudio_kdl_oracle SYSTEM PUBLIC ${orocos_kdl_INCLUDE_DIRS})
set_property(TARGET gaitstudio_kdl_oracle PROPERTY POSITION_INDEPENDENT_CODE ON)
gaitstudio_warnings(gaitstudio_kdl_oracle)

set(GAITSTUDIO_TEST_DEFS
  GAITSTUDIO_SPEJBL_URDF="${GAITSTUDIO_MODELS_DIR}/spejbl/spejbl.urdf"
  GAITSTUDIO_MODELS_DIR="${GAITSTUDIO_MODELS_DIR}"
  GAITSTUDIO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GAITSTUDIO_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources"
  GAITSTUDIO_CLI="$<TARGET_FILE:gaitstudio-cli>")

# gaitstudio_test(<name> sources... [THREADED <gtest filter>] [ENVIRONMENT <VAR=value>]): one
# GoogleTest program, its cases registered in CTest (with the environment, if given). The
# cases the filter selects run threads (solver cancel, sweeps, the CLI's SIGINT) and carry
# the `threaded` label, which the tsan test preset selects.
function(gaitstudio_test name)
  cmake_parse_arguments(T "" "THREADED;ENVIRONMENT" "" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE gaitstudio_engine GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${GAITSTUDIO_TEST_DEFS})
  gaitstudio_warnings(${name})
  set(env)
  if(T_ENVIRONMENT)
    set(env ENVIRONMENT "${T_ENVIRONMENT}")
  endif()
  if(NOT T_THREADED)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${env})
  else()
    if(NOT T_THREADED STREQUAL "*")
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${T_THREADED}" PROPERTIES ${env})
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${T_THREADED}" PROPERTIES LABELS threaded ${env})
  endif()
endfunction()

gaitstudio_test(test_dynamics_kdl test_dynamics_kdl.cpp)
target_link_libraries(test_dynamics_kdl PRIVATE gaitstudio_kdl_oracle)

gaitstudio_test(test_own_robot test_own_robot.cpp)
target_link_libraries(test_own_robot PRIVATE gaitstudio_kdl_oracle nlohmann_json::nlohmann_json)
gaitstudio_test(test_payloads test_payloads.cpp)
gaitstudio_test(test_actuators test_actuators.cpp)
target_link_libraries(test_actuators PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(test_payloads PRIVATE gaitstudio_kdl_oracle nlohmann_json::nlohmann_json)
# The gait checked in MuJoCo (issue #17): the MJCF against the engine (a third dynamics path),
# standing, the paper gait, the CLI's simulate and export-mjcf.
if(TARGET gaitstudio_sim)
  gaitstudio_test(test_simulation test_simulation.cpp)
  target_link_libraries(test_simulation PRIVATE gaitstudio_sim gaitstudio_mujoco nlohmann_json::nlohmann_json)
  add_dependencies(test_simulation gaitstudio-cli)
endif()
gaitstudio_test(test_model_loading test_model_loading.cpp)
gaitstudio_test(test_model_hostile test_model_hostile.cpp)
gaitstudio_test(test_mesh_formats test_mesh_formats.cpp)
target_link_libraries(test_model_hostile PRIVATE Threads::Threads)
gaitstudio_test(test_fuzz_regressions test_fuzz_regressions.cpp)
target_compile_definitions(test_fuzz_regressions PRIVATE GAITSTUDIO_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions")
gaitstudio_test(test_dynamics_physics test_dynamics_physics.cpp)
gaitstudio_test(test_cli test_cli.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE GAITSTUDIO_VERSION="${PROJECT_VERSION}")
add_dependencies(test_cli gaitstudio-cli)
if(GAITSTUDIO_BUILD_APP)  # the app's own command line: --help and --version without a display
  target_compile_definitions(test_cli PRIVATE GAITSTUDIO_APP="$<TARGET_FILE:gaitstudio>")
  add_dependencies(test_cli gaitstudio)
endif()
gaitstudio_test(test_concurrency test_concurrency.cpp THREADED "*")
gaitstudio_test(test_worker_pool test_worker_pool.cpp THREADED "*")
find_package(Threads REQUIRED)
target_link_libraries(test_concurrency PRIVATE Threads::Threads)
target_link_libraries(test_worker_pool PRIVATE Threads::Threads)
gaitstudio_test(test_spline test_spline.cpp)
gaitstudio_test(test_impact test_impact.cpp)
gaitstudio_test(test_leg_exchange test_leg_exchange.cpp)
gaitstudio_test(test_double_support test_double_support.cpp)
gaitstudio_test(test_gait_trajectory test_gait_trajectory.cpp)
gaitstudio_test(test_gait_problem test_gait_problem.cpp)
gaitstudio_test(test_constraint_families test_constraint_families.cpp)
target_link_libraries(test_constraint_families PRIVATE nlohmann_json::nlohmann_json)
gaitstudio_test(test_limits test_limits.cpp)
target_link_libraries(test_limits PRIVATE nlohmann_json::nlohmann_json)
gaitstudio_test(test_derivatives test_derivatives.cpp)
gaitstudio_test(test_sqp test_sqp.cpp)
gaitstudio_test(test_design_map test_design_map.cpp THREADED "DesignMap.ATwoDimensional*:CliMap.*")
target_link_libraries(test_design_map PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_design_map gaitstudio-cli)
# Design maps beyond one machine (issue #16, part 3): the slicing rule, the merge, the CLI's
# --shard, merge and --emit-slurm, all on one thread. SlurmCluster.* (label `cluster`) runs a
# 3-shard map on a one-node Slurm cluster on localhost that the fixture
# cluster.slurm_localhost_start / _stop (scripts/slurm-localhost, config in the build tree)
# starts and stops; it skips, as the fixture does, when the Slurm programs are not installed.
add_executable(test_map_shard test_map_shard.cpp)
target_link_libraries(test_map_shard PRIVATE gaitstudio_engine GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_map_shard PRIVATE ${GAITSTUDIO_TEST_DEFS})
gaitstudio_warnings(test_map_shard)
add_dependencies(test_map_shard gaitstudio-cli)
gtest_discover_tests(test_map_shard DISCOVERY_TIMEOUT 60 TEST_FILTER "-SlurmCluster.*")
set(GAITSTUDIO_SLURM_DIR ${CMAKE_CURRENT_BINARY_DIR}/slurm-localhost)
add_test(NAME cluster.slurm_localhost_start
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm-localhost start ${GAITSTUDIO_SLURM_DIR})
add_test(NAME cluster.slurm_localhost_stop
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm-localhost stop ${GAITSTUDIO_SLURM_DIR})
add_test(NAME SlurmCluster.AThreeShardMapsMergeIsTheSingleRunWhereverTheMergeDoesNotReportAPoint
         COMMAND test_map_shard --gtest_filter=SlurmCluster.*)
set_tests_properties(cluster.slurm_localhost_start PROPERTIES
  FIXTURES_SETUP slurm_localhost SKIP_RETURN_CODE 77 LABELS cluster TIMEOUT 60)
set_tests_properties(cluster.slurm_localhost_stop PROPERTIES
  FIXTURES_CLEANUP slurm_localhost LABELS cluster TIMEOUT 60)
set_tests_properties(SlurmCluster.AThreeShardMapsMergeIsTheSingleRunWhereverTheMergeDoesNotReportAPoint PROPERTIES
  FIXTURES_REQUIRED slurm_localhost LABELS cluster TIMEOUT 300
  ENVIRONMENT SLURM_CONF=${GAITSTUDIO_SLURM_DIR}/slurm.conf
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
gaitstudio_test(test_solver test_solver.cpp THREADED "Solver.Cancel*")
gaitstudio_test(test_study test_study.cpp)
target_link_libraries(test_study PRIVATE nlohmann_json::nlohmann_json)
gaitstudio_test(test_cli_optimize test_cli_optimize.cpp THREADED "CliOptimize.AnInterruptedRun*:CliOptimize.Sweep*")
target_link_libraries(test_cli_optimize PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_cli_optimize gaitstudio-cli)
gaitstudio_test(test_result_io test_result_io.cpp)
gaitstudio_test(test_trajectory_export test_trajectory_export.cpp)
gaitstudio_test(test_solver_trouble test_solver_trouble.cpp)
target_link_libraries(test_solver_trouble PRIVATE nlohmann_json::nlohmann_json)
gaitstudio_test(test_study_limits test_study_limits.cpp)
target_link_libraries(test_study_limits PRIVATE nlohmann_json::nlohmann_json)

if(GAITSTUDIO_BUILD_APP)
  add_subdirectory(ui)
endif()
# The heap in use is read from glibc's books, which count chunks parked in each thread's
# cache (tcache: up to 7 per size class and thread) as in use; with the own SQP's many small
# sizes and chunks freed on other threads than their own, that cache alone moved the count by
# ~120 KiB between sweeps. The long runs measure with it off (tests/test_long_run.cpp).
gaitstudio_test(test_long_run test_long_run.cpp ENVIRONMENT "GLIBC_TUNABLES=glibc.malloc.tcache_count=0")


# The engine's layering (scripts/check-layers.cmake; the link checks are in engine/), and the
# check itself refusing a model header that includes a run header.
add_test(NAME engine.layering COMMAND ${CMAKE_COMMAND} -DENGINE=${PROJECT_SOURCE_DIR}/engine
                                      -P ${PROJECT_SOURCE_DIR}/scripts/check-layers.cmake)
add_test(NAME engine.layering_check_refuses_an_upward_include
         COMMAND ${CMAKE_COMMAND} -DENGINE=${CMAKE_CURRENT_SOURCE_DIR}/data/layering-violation
                 -P ${PROJECT_SOURCE_DIR}/scripts/check-layers.cmake)
set_tests_properties(engine.layering_check_refuses_an_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "model/upward.hpp:6: #include \"run/sweep.hpp\": model may not include run")

# The style checks (label "style"; scripts/setup installs both tools): every C++ file formatted
# by .clang-format (scripts/check-format.cmake; scripts/format rewrites them), and clang-tidy
# with .clang-tidy on every engine source of this build's compile_commands.json (each file
# once; scripts/tidy runs the same by hand). Release build only. `ctest -LE style` leaves them
# out.
find_program(GAITSTUDIO_CLANG_FORMAT NAMES clang-format-14)
find_program(GAITSTUDIO_CLANG_TIDY NAMES clang-tidy-14)
find_program(GAITSTUDIO_RUN_CLANG_TIDY NAMES run-clang-tidy-14)
if(GAITSTUDIO_SANITIZE OR GAITSTUDIO_TSAN)
  # The same sources as the release build's checks: not run again under the sanitizers.
elseif(GAITSTUDIO_CLANG_FORMAT AND GAITSTUDIO_CLANG_TIDY AND GAITSTUDIO_RUN_CLANG_TIDY)
  add_test(NAME style.clang_format
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DCLANG_FORMAT=${GAITSTUDIO_CLANG_FORMAT}
                   -P ${PROJECT_SOURCE_DIR}/scripts/check-format.cmake)
  # The compile database may be GCC's: its -W options clang does not know are not findings.
  add_test(NAME style.clang_tidy_engine
           COMMAND ${GAITSTUDIO_RUN_CLANG_TIDY} -p ${PROJECT_BINARY_DIR} -quiet
                   -clang-tidy-binary ${GAITSTUDIO_CLANG_TIDY} -extra-arg=-Wno-unknown-warning-option
                   -j 2 "/engine/(model|dynamics|gait|optim|io|run|sim)/[a-z_]+\\.cpp$")
  set_tests_properties(style.clang_format style.clang_tidy_engine PROPERTIES LABELS style)
  set_tests_properties(style.clang_tidy_engine PROPERTIES PROCESSORS 2 TIMEOUT 2400)
else()
  message(STATUS "clang-format-14 / clang-tidy-14 not found: the style checks are not tests here (bash scripts/setup installs them)")
endif()
