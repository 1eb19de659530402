# One line per test: pipescan_add_test(<layer>/<path> [LIBS ...]) builds tests/<layer>/<path>_test.cpp.
# Tests that read ../shared get its path as PIPESCAN_SHARED_DIR and must fail (not skip) when it is missing.
function(pipescan_add_test path)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  string(REPLACE "/" "_" target "test_${path}")
  add_executable(${target} ${PIPESCAN_SOURCE_DIR}/tests/${path}_test.cpp)
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} pipescan_test_support GTest::gtest GTest::gmock
                        GTest::gtest_main pipescan_warnings)
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST
                       PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 600)
endfunction()

add_library(pipescan_test_support INTERFACE)
target_include_directories(pipescan_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(pipescan_test_support INTERFACE
  PIPESCAN_SHARED_DIR="${PIPESCAN_SHARED_DIR}" PIPESCAN_SOURCE_DIR="${PIPESCAN_SOURCE_DIR}")

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(pipeline)
add_subdirectory(sim)
add_subdirectory(viz)
add_subdirectory(reports)
add_subdirectory(app)
