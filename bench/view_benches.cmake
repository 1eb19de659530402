# The desktop app: first picture of a 1 GB log, frame times of 16x playback.
pipescan_add_bench(view LIBS pipescan_view_app)
target_include_directories(bench_view PRIVATE ${PIPESCAN_SOURCE_DIR}/tests/support)  # headless_widgets.h
