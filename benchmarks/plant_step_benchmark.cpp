// Benchmark of one RK4 step of the quadrotor plant (13 rigid-body states + 4 motor lags), and of one
// 250 Hz cascade update for comparison. Reports thread CPU nanoseconds per call (median and best
// round, so that other work on a shared 2-core VM counts as little as possible); asserts nothing.
// Built by benchmarks/CMakeLists.txt (`make bench`), or by hand against the core library:
//   g++ -O2 -std=c++17 -Icpp/control/include -Icpp/sim/include -Ibenchmarks -I/usr/include/eigen3 \
//       benchmarks/plant_step_benchmark.cpp build/dev-NAME/cpp/sim/libpigeon_sim.a \
//       build/dev-NAME/cpp/control/libpigeon_control.a -o /tmp/plant_step_benchmark
#include <algorithm>
#include <cstdio>

#include "benchmark_timing.hpp"
#include "pigeon/quadrotor_plant.hpp"
#include "pigeon/vehicle_cascade.hpp"

using pigeon_benchmark::nanoseconds_per_call;
using pigeon_benchmark::Timing;

int main() {
  pigeon::QuadrotorPlant plant;
  plant.reset_to_hover(pigeon::Vector3(0.0, 0.0, 10.0));
  const double hover_thrust = plant.parameters().mass * pigeon::kGravity / 4.0;
  const pigeon::Vector3 wind(1.0, -0.5, 0.0);
  const double dt = 1.0e-3;
  // Uneven commands that only yaw keep the body rotating while the wind drags it along, so no value
  // becomes trivial; each round starts again from hover and the vehicle stays in the air.
  const pigeon::Vector4 commands(hover_thrust * 1.001, hover_thrust * 1.001, hover_thrust * 0.999,
                                 hover_thrust * 0.999);
  double lowest_altitude = 10.0;
  const Timing plant_timing = nanoseconds_per_call(31, 20000, [&](int call) {
    if (call == 0) plant.reset_to_hover(pigeon::Vector3(0.0, 0.0, 10.0));
    plant.step(commands, wind, dt);
    if (call == 19999) lowest_altitude = std::min(lowest_altitude, plant.state().position.z());
  });

  // Two plants side by side (QuadrotorPlant::step_pair, as the lockstep simulator steps them): per plant.
  pigeon::QuadrotorPlant second_plant;
  const Timing pair_timing = nanoseconds_per_call(31, 10000, [&](int call) {
    if (call == 0) {
      plant.reset_to_hover(pigeon::Vector3(0.0, 0.0, 10.0));
      second_plant.reset_to_hover(pigeon::Vector3(1.0, 0.0, 10.0));
    }
    pigeon::QuadrotorPlant::step_pair(plant, commands, second_plant, commands, wind, dt);
    if (call == 9999) lowest_altitude = std::min(lowest_altitude, second_plant.state().position.z());
  });

  // Four side by side (QuadrotorPlant::step_four: one AVX register where the processor has AVX): per plant.
  pigeon::QuadrotorPlant third_plant, fourth_plant;
  pigeon::QuadrotorPlant* const four_plants[4] = {&plant, &second_plant, &third_plant, &fourth_plant};
  const pigeon::Vector4* const four_commands[4] = {&commands, &commands, &commands, &commands};
  const Timing four_timing = nanoseconds_per_call(31, 5000, [&](int call) {
    if (call == 0) {
      for (int k = 0; k < 4; ++k) four_plants[k]->reset_to_hover(pigeon::Vector3(k, 0.0, 10.0));
    }
    pigeon::QuadrotorPlant::step_four(four_plants, four_commands, wind, dt);
    if (call == 4999) lowest_altitude = std::min(lowest_altitude, fourth_plant.state().position.z());
  });

  pigeon::VehicleCascade cascade{pigeon::QuadrotorParameters()};
  pigeon::SensorSample sensors;
  sensors.roll_pitch_yaw = pigeon::Vector3(0.01, -0.02, 0.0);
  sensors.body_rates = pigeon::Vector3(0.1, 0.05, -0.02);
  pigeon::Vector4 sink = pigeon::Vector4::Zero();
  const Timing cascade_timing = nanoseconds_per_call(31, 20000, [&](int call) {
    if (call % 5 == 0) cascade.update_attitude(sensors, 0.02);
    sink += cascade.update_rate(sensors, 0.004);
  });

  std::printf("plant RK4 step:                 median %.1f ns, best round %.1f ns\n", plant_timing.median_ns,
              plant_timing.best_ns);
  std::printf("plant RK4 step_pair, per plant:  median %.1f ns, best round %.1f ns\n", pair_timing.median_ns / 2.0,
              pair_timing.best_ns / 2.0);
  std::printf("plant RK4 step_four, per plant:  median %.1f ns, best round %.1f ns\n", four_timing.median_ns / 4.0,
              four_timing.best_ns / 4.0);
  std::printf("cascade rate (+1/5 attitude):   median %.1f ns, best round %.1f ns\n", cascade_timing.median_ns,
              cascade_timing.best_ns);
  std::printf("lowest altitude at the end of a round %.3f m (must be above 0: airborne), sink %.3g\n", lowest_altitude,
              sink.sum());
  return 0;
}
