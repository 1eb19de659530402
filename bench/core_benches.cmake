# Benchmarks of the core layer.
pipescan_add_bench(range_extraction LIBS pipescan::core)
# Writes synthetic pings and the C++ ranges for scripts/compare_range_scipy.py (not a benchmark).
add_executable(range_dump ${CMAKE_CURRENT_SOURCE_DIR}/range_dump.cpp)
target_link_libraries(range_dump PRIVATE pipescan::core pipescan_warnings)
target_compile_definitions(range_dump PRIVATE PIPESCAN_SOURCE_DIR="${PIPESCAN_SOURCE_DIR}")
