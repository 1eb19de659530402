# reports: figures, tables, PLY and PDF for one log or a batch (issue 6 fills it).
pipescan_add_layer(reports DEPS pipescan::viz pipescan::sim)
