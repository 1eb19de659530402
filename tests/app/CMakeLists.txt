# Tests of the app layer: the pipescan executable run as a process (its path in PIPESCAN_EXE).
function(pipescan_add_app_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  pipescan_add_test(app/${name} LIBS nlohmann_json::nlohmann_json ${ARG_LIBS})
  target_compile_definitions(test_app_${name} PRIVATE PIPESCAN_EXE="$<TARGET_FILE:pipescan>")
  add_dependencies(test_app_${name} pipescan)
endfunction()

pipescan_add_app_test(info_command)
pipescan_add_app_test(sim2d_command LIBS Qt6::Gui)
pipescan_add_app_test(ranges_command LIBS pipescan::io)
pipescan_add_app_test(evaluate_command LIBS pipescan::io)
pipescan_add_app_test(track_command LIBS pipescan::io)
pipescan_add_app_test(report_command LIBS Qt6::Gui pipescan::io)
