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
pipescan_add_app_test(auto_transmit LIBS pipescan::io)
pipescan_add_app_test(fault_injection LIBS pipescan::io)
pipescan_add_app_test(hostile_input LIBS pipescan::io)
pipescan_add_app_test(input_checks LIBS pipescan::io)
pipescan_add_app_test(emulator_session LIBS pipescan::sim)
pipescan_add_app_test(live_replay LIBS pipescan::sim pipescan::pipeline)

# The end-to-end deformation evaluation: 24 rendered traversals through every stage, each goal held
# at its goal where it is met and at its measured level otherwise (BOUNDS in the script).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME DeformationEvaluation.EndToEndHoldsEachGoalAtItsMeasuredLevel
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/evaluate_deformations.py
                 $<TARGET_FILE:pipescan> --check --work ${CMAKE_CURRENT_BINARY_DIR}/deformation_evaluation)
set_tests_properties(DeformationEvaluation.EndToEndHoldsEachGoalAtItsMeasuredLevel PROPERTIES TIMEOUT 600)
# The same traversals at the Ping360's real pace (the emulator's calibrated timing), and the 2-sigma
# coverage of every figure's stated uncertainty.
add_test(NAME DeformationEvaluation.AtTheRealPaceEachGoalAndCoverageHoldsItsLevel
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/evaluate_deformations.py
                 $<TARGET_FILE:pipescan> --check --pace real --work ${CMAKE_CURRENT_BINARY_DIR}/deformation_evaluation_real)
set_tests_properties(DeformationEvaluation.AtTheRealPaceEachGoalAndCoverageHoldsItsLevel PROPERTIES TIMEOUT 600)
# The named traversals at the real pace (the paper's pool set-up, a slow fine scan, a wobbly vehicle),
# each with all sensors, without the tlog and without the Ping1D.
add_test(NAME DeformationEvaluation.TheNamedTraversalsHoldTheirLevelsWithEverySensor
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/evaluate_deformations.py
                 $<TARGET_FILE:pipescan> --suite named --check --work ${CMAKE_CURRENT_BINARY_DIR}/deformation_evaluation_named)
set_tests_properties(DeformationEvaluation.TheNamedTraversalsHoldTheirLevelsWithEverySensor PROPERTIES TIMEOUT 600)
# Silted culverts (deposits of 5-25 % of D, round and oval, with and without the Ping1D) at the real
# pace: found as deposits with height and volume within their goals and no other flag, at the measured
# 20 of 20 (docs/inspection.md).
add_test(NAME DepositEvaluation.SiltedCulvertsAreReportedAsDepositsOnly
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/evaluate_deposits.py
                 $<TARGET_FILE:pipescan> --check 20 --work ${CMAKE_CURRENT_BINARY_DIR}/deposit_evaluation)
set_tests_properties(DepositEvaluation.SiltedCulvertsAreReportedAsDepositsOnly PROPERTIES TIMEOUT 300)

# Every detector against the hand labels of the public recordings (datasets/labels), the default
# held at its measured level (BOUNDS in the script).
add_test(NAME RealLabels.TheDefaultDetectorHoldsItsLevelOnTheHandLabels
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/evaluate_real_labels.py $<TARGET_FILE:pipescan> --check)
set_tests_properties(RealLabels.TheDefaultDetectorHoldsItsLevelOnTheHandLabels PROPERTIES TIMEOUT 300)

# A ground station written from the protocol alone (no pymavlink) flies the emulator in real time.
add_test(NAME EmulatorApp.AClientWithItsOwnMavlinkArmsDrivesTwoMetresAndDisarms
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/app/fly_emulator.py $<TARGET_FILE:pipescan-emulator>
                 $<TARGET_FILE:pipescan> ${CMAKE_CURRENT_BINARY_DIR}/fly_emulator)
set_tests_properties(EmulatorApp.AClientWithItsOwnMavlinkArmsDrivesTwoMetresAndDisarms PROPERTIES TIMEOUT 60)

# Blue Robotics' own client (brping, in ../shared/clients/python) drives the emulator's two sonars.
add_test(NAME EmulatorApp.BrpingDrivesBothSonarsAsTheirFirmwareAnswers
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/app/brping_conformance.py
                 $<TARGET_FILE:pipescan-emulator>)
set_tests_properties(EmulatorApp.BrpingDrivesBothSonarsAsTheirFirmwareAnswers PROPERTIES TIMEOUT 60
  ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/../shared/clients/python:/usr/lib/python3/dist-packages")

# pipescan-emulator and pipescan-live as two processes in real time: a run the offline tools report on.
add_test(NAME LiveApp.DrivesTheEmulatorAndRecordsASessionThatReports
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/app/live_with_emulator.py
                 $<TARGET_FILE:pipescan-emulator> $<TARGET_FILE:pipescan-live> $<TARGET_FILE:pipescan>
                 ${CMAKE_CURRENT_BINARY_DIR}/live_with_emulator)
set_tests_properties(LiveApp.DrivesTheEmulatorAndRecordsASessionThatReports PROPERTIES TIMEOUT 120)

# The desktop app's classes driven in-process (QTest, offscreen), and once more in a real X server.
find_package(Qt6 REQUIRED COMPONENTS Test)
pipescan_add_test(app/view/view_interaction LIBS pipescan_view_app Qt6::Test)
pipescan_add_test(app/view/labeling LIBS pipescan_view_app Qt6::Test)
pipescan_add_test(app/view/labeling_crash LIBS pipescan_view_app Qt6::Test)
# The same window in a real X server (Xvfb, Qt's xcb platform), read back from the screen.
find_program(XVFB_RUN xvfb-run REQUIRED)
add_test(NAME ViewAppOnScreen.InARealXServer
         COMMAND ${XVFB_RUN} -a -s "-screen 0 1920x1200x24"
                 env QT_QPA_PLATFORM=xcb PIPESCAN_EXPECT_PLATFORM=xcb
                 $<TARGET_FILE:test_app_view_view_interaction> --gtest_filter=ViewAppOnScreen.*)
set_tests_properties(ViewAppOnScreen.InARealXServer PROPERTIES TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "\\[  PASSED  \\] 1 test")

# The .deb: built by cpack, its dependencies declared, unpacked and run.
add_test(NAME Package.TheDebDeclaresItsDependenciesAndItsProgramsRunUnpacked
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/app/package_deb.py ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package_deb)
set_tests_properties(Package.TheDebDeclaresItsDependenciesAndItsProgramsRunUnpacked PROPERTIES TIMEOUT 300)
