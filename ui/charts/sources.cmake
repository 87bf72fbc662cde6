target_sources(gaitstudio_ui PRIVATE
  charts/time_chart.cpp
  charts/joint_chart.cpp
  charts/ground_charts.cpp
  charts/cop_view.cpp
  charts/sweep_chart.cpp
  charts/chart_export.cpp
  charts/time_chart_view.cpp
)
