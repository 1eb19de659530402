# io: every file and wire format. Qt-free, so batch tools and tests link it alone.
pipescan_add_layer(io DEPS pipescan::core tl::expected PRIVATE_DEPS tomlplusplus::tomlplusplus)
