# libFuzzer targets (clang only): configure with -DPIPESCAN_FUZZ=ON and CC=clang CXX=clang++.
# The fuzzed sources (Ping protocol, Ping Viewer logs, tlogs, the text readers) are compiled once more into their own
# library with coverage and sanitizer instrumentation, so the fuzzer sees into them and the fuzz
# build does not depend on the rest of io. UB aborts (-fno-sanitize-recover) so it counts as a
# crash. scripts/run_fuzzers.sh builds and runs them with the seed corpora in fuzz/corpus/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PIPESCAN_FUZZ needs clang (libFuzzer); configure with CC=clang CXX=clang++")
endif()

set(pipescan_fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
set(io_dir ${PROJECT_SOURCE_DIR}/io)
file(GLOB fuzzed_sources CONFIGURE_DEPENDS ${io_dir}/src/ping_protocol/*.cpp ${io_dir}/src/pingviewer/*.cpp
     ${io_dir}/src/mavlink/*.cpp ${io_dir}/src/output/*.cpp ${io_dir}/src/io_error.cpp
     ${io_dir}/src/config/*.cpp ${io_dir}/src/session/*.cpp ${io_dir}/src/labels/*.cpp
     ${io_dir}/src/timeline/*.cpp ${io_dir}/src/spool/*.cpp)
add_library(pipescan_io_fuzzed STATIC ${fuzzed_sources})
target_include_directories(pipescan_io_fuzzed PUBLIC ${io_dir}/include PRIVATE ${io_dir}/src)
target_link_libraries(pipescan_io_fuzzed PUBLIC pipescan::core tl::expected PRIVATE tomlplusplus::tomlplusplus
                      pipescan_warnings)
target_compile_options(pipescan_io_fuzzed PRIVATE -fsanitize=fuzzer-no-link ${pipescan_fuzz_flags})

foreach(name stream_parser log_reader mavlink_parser text_readers)
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE pipescan_io_fuzzed pipescan_warnings)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${pipescan_fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${pipescan_fuzz_flags})
endforeach()
