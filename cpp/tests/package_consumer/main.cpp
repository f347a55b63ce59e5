// Links the installed pigeonlcm::pigeon_core (every layer) and uses the law and a generated message type.
#include <cstdio>
#include "pigeon/formation_avoidance_law.hpp"
#include "pigeon_msgs/neighbour_state_t.hpp"
int main() {
  pigeon::FormationAvoidanceLaw law;
  pigeon::LawInputs inputs;
  inputs.own.position = pigeon::Vector3(1, 0, 2);
  inputs.own_reference.position = pigeon::Vector3(0, 0, 2);
  pigeon_msgs::neighbour_state_t message;
  std::printf("U_x = %.3f\n", law.update(inputs, 0.05).acceleration.x());
  return message.getEncodedSize() > 0 ? 0 : 1;
}
