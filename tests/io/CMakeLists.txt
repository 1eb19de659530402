# Tests of the io layer: one pipescan_add_test line per test file.
pipescan_add_test(io/labels/range_labels LIBS pipescan::io)
pipescan_add_test(io/ping_protocol/frame LIBS pipescan::io)
pipescan_add_test(io/ping_protocol/messages LIBS pipescan::io)
pipescan_add_test(io/ping_protocol/stream_parser LIBS pipescan::io)
pipescan_add_test(io/pingviewer/log_reader LIBS pipescan::io)
pipescan_add_test(io/pingviewer/real_recordings LIBS pipescan::io)
pipescan_add_test(io/config/range_options_file LIBS pipescan::io)
