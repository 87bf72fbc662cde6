# The engine: pure C++20, no Qt.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom console_bridge)

set(GAITSTUDIO_ENGINE_SOURCES
  model/model.cpp
  model/chain.cpp
  model/mesh.cpp
  model/summary.cpp
  dynamics/kinematics.cpp
  dynamics/rnea.cpp
  dynamics/inertia_matrix.cpp
  dynamics/coriolis.cpp
  dynamics/impact.cpp
  gait/spline.cpp
  gait/leg_exchange.cpp
  gait/double_support.cpp
  gait/gait_trajectory.cpp
)

# gaitstudio_add_engine(<target> [NATIVE]): the engine library; NATIVE builds it with
# -march=native for the side-by-side benchmark.
function(gaitstudio_add_engine target)
  add_library(${target} STATIC ${GAITSTUDIO_ENGINE_SOURCES})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${target} PUBLIC Eigen3::Eigen PRIVATE assimp::assimp tinyxml2::tinyxml2 PkgConfig::URDFDOM)
  target_compile_features(${target} PUBLIC cxx_std_20)
  gaitstudio_warnings(${target})
  if(ARGN STREQUAL "NATIVE")
    target_compile_options(${target} PUBLIC -march=native)
  endif()
endfunction()

gaitstudio_add_engine(gaitstudio_engine)
