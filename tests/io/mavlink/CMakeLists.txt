# Tests of io/mavlink (MAVLink framing, messages, stream parser, tlog, telemetry units).
# Included from tests/io/CMakeLists.txt with add_subdirectory(mavlink); the paths are relative to tests/.
pipescan_add_test(io/mavlink/crc LIBS pipescan::io)
pipescan_add_test(io/mavlink/frame LIBS pipescan::io)
pipescan_add_test(io/mavlink/messages LIBS pipescan::io)
pipescan_add_test(io/mavlink/stream_parser LIBS pipescan::io)
pipescan_add_test(io/mavlink/tlog_reader LIBS pipescan::io)
pipescan_add_test(io/mavlink/tlog_writer LIBS pipescan::io)
pipescan_add_test(io/mavlink/telemetry_units LIBS pipescan::io)
pipescan_add_test(io/mavlink/tlog_summary LIBS pipescan::io)
