# core: the method and the inspection maths. Standard library and Eigen only: no I/O, no Qt, no globals.
pipescan_add_layer(core DEPS Eigen3::Eigen)
