target_sources(gaitstudio_ui PRIVATE
  charts/time_chart.cpp
  charts/joint_chart.cpp
  charts/ground_charts.cpp
  charts/cop_view.cpp
  charts/sweep_chart.cpp
  charts/chart_export.cpp
  charts/time_chart_view.cpp
  charts/map_chart.cpp
  charts/sim_charts.cpp
)
# The map chart reads map.json documents (its header names nlohmann::json).
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(gaitstudio_ui PUBLIC nlohmann_json::nlohmann_json)
