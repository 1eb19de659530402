# The desktop app: first picture of a 1 GB log, frame times of 16x playback.
pipescan_add_bench(view LIBS pipescan_view_app)
