# Paper Figs. 8-10 (Sec. IV-B-2): four vehicles form the square pc_i = (beta + alpha cos(2 pi (-i)/4),
# alpha sin(2 pi (-i)/4)) with alpha = 5/sqrt(2) m (edge 5 m; the text's "edge 2.5 m" contradicts its
# own alpha), hold it for 10 s, then fly along -Y at 0.5 m/s through two parked quadrotors 4 m apart.
# The square's vertices pass 1.5 m outside the two obstacles and midway between them, so it needs no
# avoidance: with the obstacle steering off (k3d = 0) it still keeps 1.30 m from their surfaces
# (1.36 m with it), and no two vehicles come within R_c. two-vehicle-static is the one that hits an
# obstacle without the steering.
name: four-square-static
description: Four vehicles in the paper's square cross two parked quadrotors 4 m apart (Figs. 8-10).
duration_s: 60
physics_rate_hz: 1000
seed: 1
vehicles: {count: 4}            # seeded spread within 1 m of each slot
formation:
  shape: polygon
  radius_m: 3.5355339059327378  # alpha = 5/sqrt(2): a square of edge 5 m
  center: {start: [5.0, 8.0, 2.0], velocity: [0.0, -0.5, 0.0], start_time_s: 10}
topology: complete
obstacles:                      # parked quadrotors hovering at the formation's altitude
  - {quadrotor: true, center: [3.0, 0.0, 2.0]}
  - {quadrotor: true, center: [7.0, 0.0, 2.0]}
gains:
  K1: [-2.5, -2.8]
  K2: [1.0, 1.2]
  k_x_v: 0.15
  k_y_v: -0.05
  R_o: 2.0                      # the paper's "radius 2 m" around each parked quadrotor
