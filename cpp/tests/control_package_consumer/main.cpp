// Links the installed pigeonlcm::control alone and runs one update() of the law.
#include <cstdio>
#include "pigeon/formation_avoidance_law.hpp"
int main() {
  pigeon::FormationAvoidanceLaw law;
  pigeon::LawInputs inputs;
  inputs.own.position = pigeon::Vector3(1, 0, 2);
  inputs.own_reference.position = pigeon::Vector3(0, 0, 2);
  std::printf("U_x = %.3f\n", law.update(inputs, 0.05).acceleration.x());
  return 0;
}
