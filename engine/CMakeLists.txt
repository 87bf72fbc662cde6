# The engine: pure C++20, no Qt.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom console_bridge)

set(GAITSTUDIO_ENGINE_SOURCES
  model/model.cpp
  model/chain.cpp
  model/mesh.cpp
  model/summary.cpp
  model/biped.cpp
  model/symmetry.cpp
  dynamics/kinematics.cpp
  dynamics/rnea.cpp
  dynamics/inertia_matrix.cpp
  dynamics/coriolis.cpp
  dynamics/impact.cpp
  dynamics/derivatives.cpp
  dynamics/derivatives_analytic.cpp
  gait/spline.cpp
  gait/leg_exchange.cpp
  gait/double_support.cpp
  gait/gait_trajectory.cpp
  optim/gait_problem.cpp
  optim/solver.cpp
  io/study.cpp
  io/atomic_file.cpp
  run/prepared_study.cpp
  run/study_defaults.cpp
  run/sweep.cpp
  run/worker_pool.cpp
  io/result.cpp
)

# gaitstudio_add_engine(<target> [NATIVE]): the engine library; NATIVE builds it with
# -march=native for the side-by-side benchmark.
function(gaitstudio_add_engine target)
  add_library(${target} STATIC ${GAITSTUDIO_ENGINE_SOURCES})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${target} PUBLIC Eigen3::Eigen PRIVATE tinyxml2::tinyxml2 PkgConfig::URDFDOM NLopt::nlopt nlohmann_json::nlohmann_json Threads::Threads)
  target_compile_features(${target} PUBLIC cxx_std_20)
  gaitstudio_warnings(${target})
  if(ARGN STREQUAL "NATIVE")
    target_compile_options(${target} PUBLIC -march=native)
    gaitstudio_native_warning_workaround(${target})
  endif()
endfunction()

# GCC 12.0-12.2 with AVX-512 enabled warns "'__Y' may be used uninitialized" inside its own
# avx512fintrin.h when Eigen's AVX-512 kernels are inlined (a false positive: the
# _mm*_undefined_* intrinsics; https://gcc.gnu.org/bugzilla/show_bug.cgi?id=105593, fixed in
# 12.3). Only the -march=native builds enable AVX-512; every other target keeps -Werror whole.
function(gaitstudio_native_warning_workaround target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 12.3)
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
  endif()
endfunction()

gaitstudio_add_engine(gaitstudio_engine)
if(GAITSTUDIO_BUILD_BENCH AND GAITSTUDIO_BENCH_NATIVE)
  gaitstudio_add_engine(gaitstudio_engine_native NATIVE)  # for bench/ only
endif()
