# tests of ui/render/
# RobotScene and the playback clock: no GL, offscreen platform.
gaitstudio_qt_test(test_ui_robot_scene SOURCES test_ui_robot_scene.cpp)
# The renderer (offscreen FBO) and GaitGlView in a window: Mesa llvmpipe under xvfb-run.
gaitstudio_qt_test(test_ui_render SOURCES test_ui_render.cpp GL TIMEOUT 120)
# The generated humanoids' meshes (STL in mm, OBJ, Collada) in the same renderer.
gaitstudio_qt_test(test_ui_render_humanoids SOURCES test_ui_render_humanoids.cpp GL TIMEOUT 120)
