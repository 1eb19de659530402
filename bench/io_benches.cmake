pipescan_add_bench(log_reading LIBS pipescan::io)
