target_sources(gaitstudio_ui PRIVATE
  widgets/study_document.cpp
  widgets/study_editor.cpp
  widgets/engine_runner.cpp
  widgets/progress_panel.cpp
  widgets/result_views.cpp
  widgets/sweep_dialog.cpp
  widgets/design_study_dialog.cpp
  widgets/simulation_dialog.cpp
  widgets/trajectory_export_dialog.cpp
  widgets/run_history.cpp
  widgets/main_window.cpp
)
target_compile_definitions(gaitstudio_ui PRIVATE GAITSTUDIO_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
