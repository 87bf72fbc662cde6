# QtTest programs for the ui library and the app, one CTest test each, headless:
#   gaitstudio_qt_test(<name> SOURCES … [GL] [THREADED] [TIMEOUT s])
# THREADED: the program drives the worker thread (runs, sweeps, cancel, close during a run);
# it carries the `threaded` label, which the tsan test preset selects.
# Widget and chart tests run on the offscreen platform. GL tests (GL) run under
# `xvfb-run -a` on the xcb platform with Mesa's llvmpipe: the offscreen platform has no GL
# context, and QOpenGLWidget crashes there. Every test has a timeout.
find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
find_program(GAITSTUDIO_XVFB_RUN xvfb-run REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Screenshots and exported files that reviewers may look at land here.
set(GAITSTUDIO_TEST_OUTPUT_DIR "${CMAKE_BINARY_DIR}/test-output")

# Under ThreadSanitizer: Debian's Qt is not instrumented, so TSan cannot see the locks inside
# it (a queued signal's arguments are copied inside libQt6Core under its own mutex) and reports
# every cross-thread signal as a race. ignore_noninstrumented_modules=1 drops accesses made
# inside uninstrumented libraries; our own code is still checked in full. No suppressions.
set(GAITSTUDIO_QT_TEST_ENV "")
# Under ASan, the GL tests leave allocations LeakSanitizer reports in libdbus and in Mesa's
# driver, which is unloaded at exit (its frames read "<unknown module>", so no suppression can
# name them). Leak detection is off for the GL tests only; every other test keeps it, and
# ASan's and UBSan's other checks stay on for the GL tests too.
set(GAITSTUDIO_GL_TEST_ENV "")
if(GAITSTUDIO_SANITIZE)
  set(GAITSTUDIO_GL_TEST_ENV ";ASAN_OPTIONS=detect_leaks=0")
endif()
if(GAITSTUDIO_TSAN)
  set(GAITSTUDIO_QT_TEST_ENV ";TSAN_OPTIONS=ignore_noninstrumented_modules=1 halt_on_error=1")
endif()

function(gaitstudio_qt_test name)
  cmake_parse_arguments(T "GL;THREADED" "TIMEOUT" "SOURCES" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  set(labels "ui")
  if(T_THREADED)
    list(APPEND labels threaded)
  endif()
  add_executable(${name} ${T_SOURCES})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE gaitstudio_ui Qt6::Test nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_definitions(${name} PRIVATE ${GAITSTUDIO_TEST_DEFS}
                             GAITSTUDIO_TEST_OUTPUT_DIR="${GAITSTUDIO_TEST_OUTPUT_DIR}")
  gaitstudio_warnings(${name})
  if(T_GL)
    add_test(NAME ${name} COMMAND ${GAITSTUDIO_XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb;LIBGL_ALWAYS_SOFTWARE=1${GAITSTUDIO_QT_TEST_ENV}${GAITSTUDIO_GL_TEST_ENV}"
                         TIMEOUT ${T_TIMEOUT} LABELS "${labels};gl")
  else()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen${GAITSTUDIO_QT_TEST_ENV}"
                         TIMEOUT ${T_TIMEOUT} LABELS "${labels}")
  endif()
endfunction()

include(core.cmake)
include(charts.cmake)
include(render.cmake)
include(widgets.cmake)
