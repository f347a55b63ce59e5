# Paper Figs. 12-14 (Sec. IV-C-1): three vehicles hold a triangle and fly along -Y at 1 m/s while a
# quadrotor flies across their path at 1 m/s; k_x_v = 0.65, k_y_v = -1.5, the other gains as in
# Figs. 8-10. The paper does not give the obstacle's path; ours flies west (-X) along y = -2 and
# reaches the leading vehicle's path (x = 0) when that vehicle does, 20 s into the run: a crossing at
# right angles aimed at the leading vehicle (docs/experiments.md).
name: three-triangle-moving-obstacle
description: A fixed triangle of three avoids a quadrotor crossing its path at 1 m/s (Figs. 12-14).
duration_s: 50
physics_rate_hz: 1000
seed: 1
vehicles: {count: 3}            # seeded spread within 1 m of each slot
formation:
  shape: triangle               # vehicle 0 leads, vehicles 1 and 2 behind it
  spacing_m: 2.5
  center: {start: [0.0, 9.5, 2.0], velocity: [0.0, -1.0, 0.0], start_time_s: 10}
topology: complete
obstacles:
  - {quadrotor: true, center: [10.0, -2.0, 2.0], velocity: [-1.0, 0.0], start_time_s: 10}
gains:                          # the paper's
  K1: [-2.5, -2.8]
  K2: [1.0, 1.2]
  k_x_v: 0.65
  k_y_v: -1.5
  R_o: 2.0
# Under the braking reading of (9) (along_track_sense: brake) the paper's gains succeed in most seeds
# but not all: the lateral push sends a vehicle the way the crossing obstacle is going, so it races
# it; under the default push reading they pass (docs/results.md). Tuned for the braking reading: a
# weaker lateral push, so that the along-track term brakes and lets the obstacle pass (the paper's
# advice for moving obstacles, |k_y_v| > k_x_v, taken further).
gains_tuned: {k_x_v: 0.1}
