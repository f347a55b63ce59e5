"""Split and merge (property (d) of docs/control-law.md) and hover, in the lockstep simulator with
the full cascade, judged from the plant's ground truth."""

import numpy as np

from pigeonlcm import Scenario, simulate


def two_abreast_at_a_post(spacing_m=2.4, post_radius_m=0.8):
    """Two vehicles side by side fly straight at a post centred between them."""
    return Scenario.from_dict(
        {
            "name": "split-merge",
            "duration_s": 40.0,
            "seed": 3,
            "vehicles": {"count": 2, "initial_positions": [[-spacing_m / 2, 0.0, 2.0], [spacing_m / 2, 0.0, 2.0]]},
            "formation": {
                "offsets": [[-spacing_m / 2, 0.0, 0.0], [spacing_m / 2, 0.0, 0.0]],
                "center": {"start": [0.0, 0.0, 2.0], "velocity": [0.0, -0.8, 0.0], "start_time_s": 2.0},
            },
            "topology": "complete",
            "obstacles": [{"shape": "cylinder", "center": [0.0, -12.0], "radius": post_radius_m}],
            "sensors": {"noise": False},
        }
    )


def test_a_formation_splits_around_an_obstacle_and_merges_after_it():
    # The slots are 1.2 m either side of a post of radius 0.8 m: flying the formation as it is would
    # leave 0.4 m from each centre to the post's surface, so both must give way, each on its own side.
    result = simulate(two_abreast_at_a_post())
    positions, obstacle_y = result.positions, -12.0
    abreast = np.argmin(np.abs(positions[:, :, 1] - obstacle_y), axis=0)
    left_x, right_x = positions[abreast[0], 0, 0], positions[abreast[1], 1, 0]
    # Split: abreast of the post, the post lies between them and they have opened wider than the
    # formation's 2.4 m.
    assert left_x < -0.8 and right_x > 0.8
    assert (right_x - left_x) > 2.4 + 0.4
    assert result.metrics["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
    # Noise off and the starts given, so the run is the same for every seed (measured seeds 1-4:
    # clearance 0.829 m, recovery 0.32 s, final shape error 1.1e-7 m, identical): the bounds below
    # are the measured values with room for a change of compiler, not for a change of behaviour.
    assert result.metrics["min_obstacle_clearance_m"] > 0.75
    # Merge: the shape recovers within a second of the post, and stays.
    assert result.metrics["formation_recovered"] is True
    assert result.metrics["formation_recovery_time_s"] < 1.0
    assert result.metrics["final_formation_error_m"] < 1e-4


def test_hover_holds_position_within_5_cm_under_the_full_cascade():
    # Sensor noise off, but started 0.4 m off the slot and flown in gusts, so that holding still is
    # the cascade's work and not the initial condition.
    slot = np.array([1.0, -2.0, 3.0])
    scenario = Scenario.from_dict(
        {
            "name": "hover",
            "duration_s": 25.0,
            "vehicles": {"count": 1, "initial_positions": [[1.3, -2.2, 3.15]]},
            "formation": {"offsets": [[0.0, 0.0, 0.0]], "center": {"start": slot.tolist()}},
            "sensors": {"noise": False},
            "wind": {"gust_stddev": 0.3, "gust_time_constant": 2.0},
        }
    )
    result = simulate(scenario)
    deviation = np.linalg.norm(result.positions[:, 0, :] - slot, axis=1)
    settled = result.times >= 5.0
    assert deviation[0] > 0.3
    # The gusts are seeded: largest settled deviation measured 0.026-0.042 m over seeds 1-4.
    assert deviation[settled].max() < 0.05
    assert np.all(np.isfinite(result.positions))
