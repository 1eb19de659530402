# sim: the synthetic world (pipes, the acoustic models of the Ping360 and Ping1D, vehicle motion, noise).
# nlohmann_json writes scenario.json and defects.json; it stays private to the layer.
pipescan_add_layer(sim DEPS pipescan::core pipescan::io PRIVATE_DEPS nlohmann_json::nlohmann_json)
