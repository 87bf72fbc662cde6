# tests of ui/widgets/ (the main window, the study editor, the worker, the sweep dialog)
gaitstudio_qt_test(test_main_window SOURCES test_main_window.cpp widget_support.hpp TIMEOUT 400)
