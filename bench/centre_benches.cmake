# Centre estimation (core/centre): cost per update of each stage.
pipescan_add_bench(centre_estimation LIBS pipescan::core)
