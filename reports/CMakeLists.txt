# reports: figures, tables, PLY and PDF for one log or a batch.
pipescan_add_layer(reports DEPS pipescan::pipeline pipescan::viz Qt6::Gui)
