# pigeonlcm::sim: the plant, sensors, wind, obstacle field (FCL), network model and the lockstep
# simulator that runs them with the control layer. FCL stays behind obstacle_field.cpp, so it is
# private.
pigeon_add_layer_library(pigeon_sim sim)
target_link_libraries(pigeon_sim PUBLIC pigeon_control PRIVATE fcl)
