# tests of ui/charts/
gaitstudio_qt_test(test_ui_charts SOURCES test_ui_charts.cpp)
gaitstudio_qt_test(test_ui_chart_export SOURCES test_ui_chart_export.cpp)
