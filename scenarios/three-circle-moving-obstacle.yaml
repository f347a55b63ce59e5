# Paper Figs. 15-17 (Sec. IV-C-2): three vehicles on a circle of radius 3 m that turns at 0.05 rad/s
# while its centre flies at (0.4, -0.4) m/s, avoiding a quadrotor that moves at 1 m/s; k_x_v = 0.65,
# k_y_v = -1.5, the other gains as in Figs. 8-10. The obstacle's path is ours, as in Figs. 12-14: it
# flies west (-X) along y = -0.25 and reaches the leading vehicle (vehicle 2, then ahead of the centre
# in the direction of travel) at the moment that vehicle gets there, 25 s into the run; it crosses the
# formation's path at 45 degrees (docs/experiments.md).
name: three-circle-moving-obstacle
description: A rotating circle of three avoids a quadrotor flying across its path at 1 m/s (Figs. 15-17).
duration_s: 50
physics_rate_hz: 1000
seed: 1
vehicles: {count: 3}            # seeded spread within 1 m of each slot
formation:
  shape: circle                 # the paper's alpha (cos(gamma t + 2 pi (i-1)/3), sin(...))
  radius_m: 3.0
  rotation_rate_rad_s: 0.05
  center: {start: [-4.0, 8.0, 2.0], velocity: [0.4, -0.4, 0.0], start_time_s: 10}
topology: complete
obstacles:
  - {quadrotor: true, center: [14.0, -0.25, 2.0], velocity: [-1.0, 0.0], start_time_s: 15}
gains:                          # the paper's
  K1: [-2.5, -2.8]
  K2: [1.0, 1.2]
  k_x_v: 0.65
  k_y_v: -1.5
  R_o: 2.0
# Under the braking reading of (9) (along_track_sense: brake) the paper's gains let the obstacle hit
# the leading vehicle in most seeds; under the default push reading they pass (docs/results.md).
# Tuned for the braking reading as for Figs. 12-14: a weaker lateral push, so that the vehicle brakes.
gains_tuned: {k_x_v: 0.1}
