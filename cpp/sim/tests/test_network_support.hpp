// A network with every impairment switched on, shared by the network tests.
#pragma once

#include "pigeon/network_model.hpp"

namespace pigeon_test {

inline pigeon::NetworkParameters impaired_network() {
  pigeon::NetworkParameters parameters;
  parameters.latency = 0.04;
  parameters.jitter = 0.03;
  parameters.loss_probability = 0.1;
  parameters.burst_enter_probability = 0.05;
  parameters.burst_exit_probability = 0.3;
  parameters.burst_loss_probability = 0.8;
  parameters.range = 12.0;
  return parameters;
}

}  // namespace pigeon_test
