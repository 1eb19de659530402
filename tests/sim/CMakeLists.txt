# Tests of the sim layer: one pipescan_add_test line per test file.
pipescan_add_test(sim/pipe_model LIBS pipescan::sim)
pipescan_add_test(sim/ping360_model LIBS pipescan::sim)
pipescan_add_test(sim/trajectory LIBS pipescan::sim)
pipescan_add_test(sim/simulation LIBS pipescan::sim)
pipescan_add_test(sim/dataset_writer LIBS pipescan::sim)
pipescan_add_test(sim/simulation_config LIBS pipescan::sim)
pipescan_add_test(sim/vehicle_dynamics LIBS pipescan::sim)
pipescan_add_test(sim/wall_contact LIBS pipescan::sim)
