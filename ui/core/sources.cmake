target_sources(gaitstudio_ui PRIVATE
  core/gait_view_data.cpp
  core/units.cpp
)
