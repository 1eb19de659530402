# viz: drawing with Qt Gui (QPainter/QImage) and OpenCV (polar warps, colour maps); headless-capable.
pipescan_add_layer(viz DEPS pipescan::core pipescan::io Qt6::Gui PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(pipescan_viz SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
