cmake_minimum_required(VERSION 3.25)
project(GaitStudio VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GAITSTUDIO_BUILD_APP "Build the Qt 6 app, the ui library and the CLI's --plots" ON)
option(GAITSTUDIO_BUILD_TESTS "Build the tests (needs KDL and GoogleTest)" ON)
option(GAITSTUDIO_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GAITSTUDIO_BENCH_NATIVE "Also build the benchmarks against a -march=native engine" ON)
option(GAITSTUDIO_SANITIZE "Build everything with ASan and UBSan" OFF)
option(GAITSTUDIO_TSAN "Build everything with ThreadSanitizer" OFF)

# Our own targets are warning-free with -Werror; dependencies' headers are SYSTEM.
function(gaitstudio_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endfunction()

if(GAITSTUDIO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GAITSTUDIO_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# The bundled model, found by the CLI when no --urdf is given (also at install time).
set(GAITSTUDIO_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models")

add_subdirectory(engine)
if(GAITSTUDIO_BUILD_APP)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

if(GAITSTUDIO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GAITSTUDIO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
