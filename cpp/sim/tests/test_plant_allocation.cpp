// Proves that the real-time path does not touch the heap: allocation_counter.hpp replaces the global
// operator new/delete of this executable to count allocations, and 10,000 plant steps with the
// cascade's updates, sensor samples and wind steps must leave the count unchanged after construction.
#include <cstdio>
#include <vector>

#include "allocation_counter.hpp"
#include "pigeon/quadrotor_plant.hpp"
#include "pigeon/sensor_model.hpp"
#include "pigeon/vehicle_cascade.hpp"
#include "pigeon/wind_model.hpp"
#include "test_support.hpp"

using namespace pigeon;

int main() {
  // The counter counts: one vector allocation moves it.
  const long long before_vector = pigeon_test::allocation_count().load();
  {
    std::vector<double> probe(16, 1.0);
    CHECK(probe.size() == 16);
  }
  CHECK(pigeon_test::allocation_count().load() == before_vector + 1);

  QuadrotorPlant plant;
  plant.reset_to_hover(Vector3(0.0, 0.0, 10.0));
  VehicleCascade cascade{QuadrotorParameters()};
  SensorModel sensors(SensorNoiseParameters(), 42);
  WindParameters wind_parameters;
  wind_parameters.steady = Vector3(1.0, 0.5, 0.0);
  wind_parameters.gust_stddev = 0.5;
  WindModel wind(wind_parameters, 7);
  Vector4 commands = Vector4::Constant(plant.parameters().mass * kGravity / 4.0);
  const Vector3 reference(0.5, -0.5, 10.0);

  const long long before_loop = pigeon_test::allocation_count().load();
  for (int step = 0; step < 10000; ++step) {
    const Vector3 wind_velocity = wind.step(1.0e-3);
    const SensorSample sample = sensors.sample(plant.state(), 1.0e-3);
    if (step % 50 == 0) {
      cascade.set_acceleration_command(-2.5 * (sample.kinematics.position - reference) -
                                       2.8 * sample.kinematics.velocity);
    }
    if (step % 20 == 0) cascade.update_attitude(sample, 0.02);
    if (step % 4 == 0) commands = cascade.update_rate(sample, 0.004);
    plant.step(commands, wind_velocity, 1.0e-3);
  }
  const long long allocations_in_loop = pigeon_test::allocation_count().load() - before_loop;
  std::printf("allocations in 10000 steps: %lld; vehicle at (%.2f, %.2f, %.2f)\n", allocations_in_loop,
              plant.state().position.x(), plant.state().position.y(), plant.state().position.z());
  CHECK(allocations_in_loop == 0);
  CHECK((plant.state().position - reference).norm() < 1.0);  // the loop did fly the vehicle
  return pigeon_test::test_exit_code();
}
