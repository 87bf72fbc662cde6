# The Qt 6 Widgets layer: shared view data (core/), chart builders and exporters (charts/),
# the OpenGL renderer and its widget (render/), and the app's widgets and main window
# (widgets/). One static library, gaitstudio_ui, used by the app, by the CLI's --plots and by
# the tests. Each area lists its own sources in <area>/sources.cmake. The engine stays Qt-free.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Charts OpenGL OpenGLWidgets Svg)

add_library(gaitstudio_ui STATIC)
set_target_properties(gaitstudio_ui PROPERTIES AUTOMOC ON AUTORCC ON)
include(core/sources.cmake)
include(charts/sources.cmake)
include(render/sources.cmake)
include(widgets/sources.cmake)
# "ui/charts/…" includes from the repository root; the engine's "optim/…" from engine/.
target_include_directories(gaitstudio_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaitstudio_ui PUBLIC gaitstudio_engine Qt6::Core Qt6::Gui Qt6::Widgets Qt6::Charts
                      Qt6::OpenGL Qt6::OpenGLWidgets Qt6::Svg)
target_compile_definitions(gaitstudio_ui PUBLIC QT_NO_KEYWORDS)
# The MuJoCo simulation (engine/sim/, option GAITSTUDIO_WITH_MUJOCO): Run ▸ Simulate in
# MuJoCo… With it off, the menu entry is disabled and says why.
if(TARGET gaitstudio_sim)
  target_link_libraries(gaitstudio_ui PUBLIC gaitstudio_sim)
  target_compile_definitions(gaitstudio_ui PUBLIC GAITSTUDIO_HAS_MUJOCO=1)
else()
  target_compile_definitions(gaitstudio_ui PUBLIC GAITSTUDIO_HAS_MUJOCO=0)
endif()
gaitstudio_warnings(gaitstudio_ui)
