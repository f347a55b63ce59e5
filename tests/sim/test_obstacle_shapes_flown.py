"""A box and a waypoint-moving obstacle flown in the lockstep simulator: the vehicle must avoid
each, judged by the ground-truth clearance to the obstacle's true shape (the box's faces, not the
circumscribed cylinder the law steers around), and the same flight with obstacle steering off
(k3d = 0) must hit it, so the avoidance is what passes the test."""

import numpy as np
import pytest

from pigeonlcm import Scenario, simulate

BODY_RADIUS = 0.25  # m, the default vehicle's body_radius (the collision metrics' vehicle radius)
BOX_CENTRE = np.array([0.3, -10.0, 2.0])
BOX_HALF_EXTENTS = np.array([1.2, 0.3, 2.0])  # long across the path: circumscribed radius 1.24 m
SPHERE_RADIUS = 0.4
# Across the path, onto it and away: on the leg from (0.5, -10) to (-0.5, -12) and the turn after it
# while the vehicle comes by (t = 14-18 s), so the obstacle is moving during the encounter.
SPHERE_WAYPOINTS = [[-3.0, -8.0, 2.0], [0.5, -10.0, 2.0], [-0.5, -12.0, 2.0], [3.0, -14.0, 2.0]]


def one_vehicle_along_minus_y(obstacle, k3d=None, seed=4):
    """One vehicle at 0.8 m/s along -Y from the origin from t = 2 s, straight at the obstacle."""
    return Scenario.from_dict(
        {
            "name": "obstacle-shape",
            "duration_s": 30.0,
            "seed": seed,
            "vehicles": {"count": 1, "initial_positions": [[0.0, 0.0, 2.0]]},
            "formation": {
                "offsets": [[0.0, 0.0, 0.0]],
                "center": {"start": [0.0, 0.0, 2.0], "velocity": [0.0, -0.8, 0.0], "start_time_s": 2.0},
            },
            "obstacles": [obstacle],
            **({"gains": {"k3d": k3d}} if k3d is not None else {}),
        }
    )


def clearance_to_box(positions):
    """Body-surface to box-surface distance, exact for an axis-aligned box; 0 from outside once the
    centre is inside, minus the body radius."""
    outside = np.maximum(np.abs(positions - BOX_CENTRE) - BOX_HALF_EXTENTS, 0.0)
    return np.linalg.norm(outside, axis=-1) - BODY_RADIUS


def box_flight(k3d=None, seed=4):
    box = {"shape": "box", "center": BOX_CENTRE.tolist(), "half_extents": BOX_HALF_EXTENTS.tolist()}
    return simulate(one_vehicle_along_minus_y(box, k3d, seed))


def sphere_flight(k3d=None, seed=4):
    sphere = {"shape": "sphere", "radius": SPHERE_RADIUS, "waypoints": SPHERE_WAYPOINTS, "speed": 0.5}
    return simulate(one_vehicle_along_minus_y({**sphere, "start_time_s": 3.0}, k3d, seed))


@pytest.mark.parametrize("seed", [1, 4])
def test_a_box_across_the_path_is_avoided_with_clearance_to_its_faces(seed):
    result = box_flight(seed=seed)
    clearance = clearance_to_box(result.positions[:, 0, :])
    # Measured over seeds 1-8: 0.21-0.24 m; blind (k3d = 0) the centre goes through the box.
    assert clearance.min() > 0.1, clearance.min()
    assert result.metrics["collisions"]["vehicle_obstacle"] == 0
    # the simulator's recorded (FCL) clearance is to the same true shape, from the vehicle's centre
    np.testing.assert_allclose(result.obstacle_clearances[:, 0], clearance + BODY_RADIUS, atol=1e-6)
    assert result.positions[-1, 0, 1] < BOX_CENTRE[1] - 5.0  # past it, not stopped in front of it


def test_a_box_across_the_path_is_hit_with_obstacle_steering_off():
    clearance = clearance_to_box(box_flight(k3d=0.0).positions[:, 0, :])
    assert clearance.min() < 0.0, clearance.min()


@pytest.mark.parametrize("seed", [1, 4])
def test_a_sphere_moving_along_waypoints_is_avoided(seed):
    result = sphere_flight(seed=seed)
    # the track is the polyline: the obstacle passed through every waypoint after the first
    for waypoint in SPHERE_WAYPOINTS[1:]:
        assert np.linalg.norm(result.obstacle_centres[:, 0, :] - waypoint, axis=-1).min() < 0.05, waypoint
    clearance = np.linalg.norm(result.positions[:, 0, :] - result.obstacle_centres[:, 0, :], axis=-1)
    clearance -= SPHERE_RADIUS + BODY_RADIUS
    closest = int(clearance.argmin())
    # Measured over seeds 1-8: 0.757-0.769 m; blind -0.28 to -0.31 m.
    assert clearance[closest] > 0.3, clearance[closest]
    assert 12.0 < result.times[closest] < 20.0  # the encounter happened, on the obstacle's moving legs
    assert result.metrics["collisions"]["vehicle_obstacle"] == 0


def test_a_sphere_moving_along_waypoints_is_hit_with_obstacle_steering_off():
    result = sphere_flight(k3d=0.0)
    clearance = np.linalg.norm(result.positions[:, 0, :] - result.obstacle_centres[:, 0, :], axis=-1)
    assert (clearance - SPHERE_RADIUS - BODY_RADIUS).min() < 0.0
