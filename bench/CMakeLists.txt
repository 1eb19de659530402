# Google Benchmark programs: pipescan_add_bench(<name> LIBS ...) builds bench/<name>_bench.cpp.
# Figures go in docs/ as ratios against a baseline measured in the same run.
function(pipescan_add_bench name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(bench_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}_bench.cpp)
  target_link_libraries(bench_${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main
                        pipescan_warnings)
  target_compile_definitions(bench_${name} PRIVATE PIPESCAN_SHARED_DIR="${PIPESCAN_SHARED_DIR}"
                             PIPESCAN_SOURCE_DIR="${PIPESCAN_SOURCE_DIR}")
endfunction()

# One file of pipescan_add_bench lines per layer, so each can grow on its own.
include(${CMAKE_CURRENT_SOURCE_DIR}/core_benches.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/io_benches.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim_benches.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/centre_benches.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/inspect_benches.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/view_benches.cmake OPTIONAL)
