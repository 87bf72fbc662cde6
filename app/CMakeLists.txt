find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CONSOLE_BRIDGE REQUIRED IMPORTED_TARGET console_bridge)

add_executable(gaitstudio-cli cli_main.cpp)
target_link_libraries(gaitstudio-cli PRIVATE gaitstudio_engine nlohmann_json::nlohmann_json)
target_compile_definitions(gaitstudio-cli PRIVATE
  GAITSTUDIO_DEFAULT_URDF="${GAITSTUDIO_MODELS_DIR}/spejbl/spejbl.urdf")
gaitstudio_warnings(gaitstudio-cli)
