# Tests of the viz layer: one pipescan_add_test line per test file.
pipescan_add_test(viz/colour_map LIBS pipescan::viz)
pipescan_add_test(viz/sonar_fan LIBS pipescan::viz)
pipescan_add_test(viz/plot LIBS pipescan::viz)
