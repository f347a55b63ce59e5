# pigeonlcm::control: the law (4)-(10), its two baselines (APF, MPC), the formation reference and
# the onboard cascade (eq. (11), attitude and rate loops, mixer). Needs Eigen only.
pigeon_add_layer_library(pigeon_control control)
target_link_libraries(pigeon_control PUBLIC Eigen3::Eigen)
