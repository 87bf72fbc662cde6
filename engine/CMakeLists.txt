# The engine: pure C++20, no Qt.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom console_bridge)

# One static library per layer, each linking only the layers below it:
#   core < model < dynamics < gait < optim < io < run
# (README, "Layout"). gaitstudio_engine is all of them. An include of a higher layer's
# header is refused by the test engine.layering (scripts/check-layers); a call into a higher
# layer fails to link the layer's link check below.
set(GAITSTUDIO_LAYERS core model dynamics gait optim io run)
set(GAITSTUDIO_model_SOURCES model/model.cpp model/chain.cpp model/mesh.cpp model/biped.cpp model/symmetry.cpp)
set(GAITSTUDIO_dynamics_SOURCES
  dynamics/kinematics.cpp dynamics/rnea.cpp dynamics/inertia_matrix.cpp dynamics/coriolis.cpp
  dynamics/impact.cpp dynamics/derivatives.cpp dynamics/derivatives_analytic.cpp)
set(GAITSTUDIO_gait_SOURCES gait/spline.cpp gait/leg_exchange.cpp gait/double_support.cpp gait/gait_trajectory.cpp gait/gait_start.cpp gait/walk.cpp)
set(GAITSTUDIO_optim_SOURCES
  optim/gait_problem.cpp optim/sqp.cpp optim/solver.cpp optim/limits.cpp
  optim/constraints/registry.cpp optim/constraints/gradient_rows.cpp
  optim/constraints/actuator_envelope.cpp
  optim/constraints/torque.cpp optim/constraints/joint_velocity.cpp optim/constraints/joint_range.cpp
  optim/constraints/normal_force.cpp optim/constraints/friction_cone.cpp optim/constraints/cop.cpp
  optim/constraints/lateral_separation.cpp optim/constraints/swing_clearance.cpp
  optim/constraints/half_step_length.cpp optim/constraints/imposed_speed.cpp
  optim/constraints/hip_ankle_distance.cpp optim/constraints/impulse_normal.cpp
  optim/constraints/impulse_friction.cpp optim/constraints/rear_foot_takeoff.cpp)
set(GAITSTUDIO_io_SOURCES io/study.cpp io/atomic_file.cpp io/text_file.cpp)
set(GAITSTUDIO_run_SOURCES
  run/prepared_study.cpp run/study_defaults.cpp run/model_summary.cpp run/sweep.cpp run/worker_pool.cpp
  run/result.cpp run/sweep_file.cpp run/trajectory_export.cpp run/design_map.cpp run/energy.cpp
  run/map_shard.cpp run/map_file.cpp)
set(GAITSTUDIO_model_DEPS gaitstudio_core PRIVATE tinyxml2::tinyxml2 PkgConfig::URDFDOM)
set(GAITSTUDIO_dynamics_DEPS gaitstudio_model)
set(GAITSTUDIO_gait_DEPS gaitstudio_dynamics)
set(GAITSTUDIO_optim_DEPS gaitstudio_gait PRIVATE NLopt::nlopt)
set(GAITSTUDIO_io_DEPS gaitstudio_optim PRIVATE nlohmann_json::nlohmann_json)
set(GAITSTUDIO_run_DEPS gaitstudio_io nlohmann_json::nlohmann_json PRIVATE Threads::Threads)

add_library(gaitstudio_core INTERFACE)  # core/types.hpp: header only
target_include_directories(gaitstudio_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitstudio_core INTERFACE Eigen3::Eigen)
target_compile_features(gaitstudio_core INTERFACE cxx_std_20)
foreach(layer IN LISTS GAITSTUDIO_LAYERS)
  if(layer STREQUAL "core")
    continue()
  endif()
  add_library(gaitstudio_${layer} STATIC ${GAITSTUDIO_${layer}_SOURCES})
  target_link_libraries(gaitstudio_${layer} PUBLIC ${GAITSTUDIO_${layer}_DEPS})
  gaitstudio_warnings(gaitstudio_${layer})
  # The link check: every object of the layer, linked against the layers below only, so a
  # call into a higher layer is an undefined symbol here.
  add_executable(gaitstudio_layer_check_${layer} layer_check.cpp)
  target_link_libraries(gaitstudio_layer_check_${layer} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,gaitstudio_${layer}>")
endforeach()
add_library(gaitstudio_engine INTERFACE)
target_link_libraries(gaitstudio_engine INTERFACE gaitstudio_run)

# gaitstudio_add_native_engine(<target>): the layers bench_dynamics uses (model and
# dynamics) as one library built with -march=native, for the side-by-side benchmark. Only
# those two: the other layers built a second time took ~450 s of compile jobs (.ninja_log)
# in every release build, CI's included, and no program linked them.
function(gaitstudio_add_native_engine target)
  add_library(${target} STATIC ${GAITSTUDIO_model_SOURCES} ${GAITSTUDIO_dynamics_SOURCES})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${target} PUBLIC Eigen3::Eigen PRIVATE tinyxml2::tinyxml2 PkgConfig::URDFDOM)
  target_compile_features(${target} PUBLIC cxx_std_20)
  gaitstudio_warnings(${target})
  target_compile_options(${target} PUBLIC -march=native)
  gaitstudio_native_warning_workaround(${target})
  # The same sources as the layers: kept out of compile_commands.json, so that clang-tidy
  # (style.clang_tidy_engine) checks each engine file once.
  set_target_properties(${target} PROPERTIES EXPORT_COMPILE_COMMANDS OFF)
endfunction()

# GCC 12.0-12.2 with AVX-512 enabled warns "'__Y' may be used uninitialized" inside its own
# avx512fintrin.h when Eigen's AVX-512 kernels are inlined (a false positive: the
# _mm*_undefined_* intrinsics; https://gcc.gnu.org/bugzilla/show_bug.cgi?id=105593, fixed in
# 12.3). On an AVX2 machine without AVX-512 (seen on an AMD EPYC), GCC 12.2 instead warns
# "array subscript '__m256d_u[0]' is partly outside array bounds" where Eigen loads a 3-vector
# temporary (a cross product) with a 4-wide packet to assign it into a block of a fixed 6x12
# matrix (dynamics/kernels.hpp, swingSoleJacobianT): a false positive, since Eigen takes that
# packet path only for a block of 4 or more rows at run time and this one has 3. Only the
# -march=native builds get these; every other target keeps -Werror whole.
function(gaitstudio_native_warning_workaround target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 12.3)
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized
                                             -Wno-array-bounds)
  endif()
endfunction()

if(GAITSTUDIO_BUILD_BENCH AND GAITSTUDIO_BENCH_NATIVE)
  gaitstudio_add_native_engine(gaitstudio_engine_native)  # for bench/ only
endif()

# engine/sim: the gait walked in MuJoCo (docs/simulation.md), its own library above run, used
# by the CLI and the app, never by the optimiser. Debian's mujocoConfig.cmake names an include
# folder that the package does not ship (/usr/include/libqhull_r/), which CMake refuses at
# generate time; so the header and the library are found directly.
if(GAITSTUDIO_WITH_MUJOCO)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
  find_library(MUJOCO_LIBRARY mujoco REQUIRED)
  add_library(gaitstudio_mujoco INTERFACE)
  target_include_directories(gaitstudio_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(gaitstudio_mujoco INTERFACE ${MUJOCO_LIBRARY})
  add_library(gaitstudio_sim STATIC sim/mjcf.cpp sim/simulation.cpp sim/sim_files.cpp)
  target_link_libraries(gaitstudio_sim PUBLIC gaitstudio_run PRIVATE gaitstudio_mujoco nlohmann_json::nlohmann_json)
  target_compile_definitions(gaitstudio_sim PUBLIC GAITSTUDIO_HAS_MUJOCO=1)
  gaitstudio_warnings(gaitstudio_sim)
endif()
