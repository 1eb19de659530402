# Tests of the pipeline layer: one pipescan_add_test line per test file.
pipescan_add_test(pipeline/inspection_pipeline LIBS pipescan::pipeline)
pipescan_add_test(pipeline/inspection_run LIBS pipescan::pipeline)
pipescan_add_test(pipeline/live_config LIBS pipescan::pipeline)
pipescan_add_test(pipeline/live_closed_loop LIBS pipescan::pipeline pipescan::sim)
pipescan_add_test(pipeline/live_seeds LIBS pipescan::pipeline pipescan::sim pipescan::viz)
pipescan_add_test(pipeline/review/profile_index LIBS pipescan::pipeline)
pipescan_add_test(pipeline/review/label_session LIBS pipescan::pipeline)
pipescan_add_test(pipeline/options_toml LIBS pipescan::pipeline)
