# tests of ui/widgets/ (the main window, the study editor, the worker, the sweep dialog)
gaitstudio_qt_test(test_main_window SOURCES test_main_window.cpp widget_support.hpp THREADED TIMEOUT 400)
# Alone on the machine: it measures the event loop's latency during a solve.
set_tests_properties(test_main_window PROPERTIES RUN_SERIAL TRUE)
add_dependencies(test_main_window gaitstudio-cli)  # File ▸ Open of the CLI's sweep.json
# The app with its 3D view on a real GL context (xvfb), writing screenshots after a solve.
gaitstudio_qt_test(test_app_gl SOURCES test_app_gl.cpp widget_support.hpp GL THREADED TIMEOUT 300)
# The first window on a laptop's and a desktop's screen (and the screenshots of docs/app.md).
foreach(screen 1366x768 1920x1080)
  add_test(NAME test_app_gl_${screen}
           COMMAND ${GAITSTUDIO_XVFB_RUN} -a -s "-screen 0 ${screen}x24" $<TARGET_FILE:test_app_gl>
                   theWindowFitsTheScreen)
  set_tests_properties(test_app_gl_${screen} PROPERTIES
                       ENVIRONMENT "QT_QPA_PLATFORM=xcb;LIBGL_ALWAYS_SOFTWARE=1${GAITSTUDIO_QT_TEST_ENV}${GAITSTUDIO_GL_TEST_ENV}"
                       TIMEOUT 300 LABELS "ui;gl")
endforeach()
# The app under hostile conditions: close, cancel and open during runs and sweeps; writes onto
# read-only and full tmpfs mounts (root only; skipped, saying why, otherwise).
gaitstudio_qt_test(test_app_hostile SOURCES test_app_hostile.cpp widget_support.hpp THREADED TIMEOUT 900)
# The study editor's joint table as a spreadsheet (units, multi-cell edits, mirror, paste).
gaitstudio_qt_test(test_study_editor SOURCES test_study_editor.cpp widget_support.hpp)
# Run ▸ Simulate in MuJoCo…: a short simulation of the solved paper gait, cancel, export, and
# a simulation marked as the previous result's (the simulation tests skip without MuJoCo).
gaitstudio_qt_test(test_simulation_dialog SOURCES test_simulation_dialog.cpp widget_support.hpp THREADED TIMEOUT 300)
