# Tests of the app layer (the CLI run as a process): one pipescan_add_test line per test file.
pipescan_add_test(app/info_command LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_app_info_command PRIVATE PIPESCAN_EXE="$<TARGET_FILE:pipescan>")
add_dependencies(test_app_info_command pipescan)
