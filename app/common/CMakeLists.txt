# What the executables share: the CLI's entry point, option checks, and the inspection options that
# `inspect`, `report` and pipescan-view declare the same way, and the session the inputs name.
add_library(pipescan_app_common STATIC inspection_cli.cpp session_inputs.cpp)
target_include_directories(pipescan_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pipescan_app_common PUBLIC pipescan::pipeline CLI11::CLI11 PRIVATE pipescan_warnings)
target_precompile_headers(pipescan_app_common PRIVATE <CLI/CLI.hpp>)
