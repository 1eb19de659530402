# io: every file and wire format. Qt-free, so batch tools and tests link it alone.
pipescan_add_layer(io DEPS pipescan::core tl::expected PRIVATE_DEPS tomlplusplus::tomlplusplus pcl_common pcl_io)
# PCL headers are only included by io/src/ply/*.cpp.
target_include_directories(pipescan_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(pipescan_io PRIVATE ${PCL_DEFINITIONS})
