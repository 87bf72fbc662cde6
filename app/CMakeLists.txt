find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(CLI11 2 REQUIRED)  # Debian libcli11-dev: the CLI's subcommands, options and help

add_executable(gaitstudio-cli cli_main.cpp cli_init.cpp cli_inspect.cpp cli_optimize.cpp cli_sweep.cpp cli_map.cpp cli_shard.cpp
                              cli_export.cpp cli_simulate.cpp)
target_link_libraries(gaitstudio-cli PRIVATE gaitstudio_engine nlohmann_json::nlohmann_json Threads::Threads
  CLI11::CLI11)
target_compile_definitions(gaitstudio-cli PRIVATE
  GAITSTUDIO_DEFAULT_URDF="${GAITSTUDIO_MODELS_DIR}/spejbl/spejbl.urdf"
  GAITSTUDIO_DEFAULT_STUDY="${PROJECT_SOURCE_DIR}/resources/studies/spejbl-paper.json"
  GAITSTUDIO_VERSION="${PROJECT_VERSION}")
# --plots draws with ui/charts/ (Qt); a build without the Qt layer refuses the option.
if(GAITSTUDIO_BUILD_APP)
  target_sources(gaitstudio-cli PRIVATE cli_plots.cpp)
  target_link_libraries(gaitstudio-cli PRIVATE gaitstudio_ui)
else()
  target_sources(gaitstudio-cli PRIVATE cli_plots_none.cpp)
endif()
if(TARGET gaitstudio_sim)
  target_link_libraries(gaitstudio-cli PRIVATE gaitstudio_sim)
endif()
gaitstudio_warnings(gaitstudio-cli)

if(GAITSTUDIO_BUILD_APP)
  add_executable(gaitstudio gui_main.cpp)
  target_link_libraries(gaitstudio PRIVATE gaitstudio_ui)
  target_compile_definitions(gaitstudio PRIVATE GAITSTUDIO_VERSION="${PROJECT_VERSION}")
  gaitstudio_warnings(gaitstudio)
endif()
