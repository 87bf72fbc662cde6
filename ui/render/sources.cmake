target_sources(gaitstudio_ui PRIVATE
  render/camera.cpp
  render/camera.hpp
  render/gait_gl_view.cpp
  render/gait_gl_view.hpp
  render/gait_playback.cpp
  render/gait_playback.hpp
  render/gait_renderer.cpp
  render/gait_renderer.hpp
  render/offscreen.cpp
  render/offscreen.hpp
  render/robot_scene.cpp
  render/robot_scene.hpp
)
