# The pipescan command-line tool: one <name>_command.cpp per subcommand, registered in main.cpp.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pipescan ${command_sources})
target_link_libraries(pipescan PRIVATE pipescan::io pipescan::sim pipescan::viz pipescan::reports pipescan_app_common CLI11::CLI11 nlohmann_json::nlohmann_json
                      pipescan_warnings)
# CLI11 is header-only and heavy: one precompiled copy for every command's file (each took ~20 s).
target_precompile_headers(pipescan PRIVATE <CLI/CLI.hpp>)
