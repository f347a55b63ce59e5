# The runtime tests encode and decode generated messages themselves.
pigeon_add_layer_tests(pigeon_runtime pigeon_lcm_messages)
