# tests of ui/charts/
gaitstudio_qt_test(test_ui_charts SOURCES test_ui_charts.cpp)
gaitstudio_qt_test(test_ui_chart_export SOURCES test_ui_chart_export.cpp)
# gaitstudio-cli … --plots, run as a user would (no display).
gaitstudio_qt_test(test_ui_cli_plots SOURCES test_ui_cli_plots.cpp TIMEOUT 300)
add_dependencies(test_ui_cli_plots gaitstudio-cli)
# the design map's chart (ui/charts/map_chart.hpp)
gaitstudio_qt_test(test_ui_map_chart SOURCES test_ui_map_chart.cpp)
