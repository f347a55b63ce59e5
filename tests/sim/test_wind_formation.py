"""A four-vehicle formation flown in steady wind with gusts in the lockstep simulator, against the
same seed in calm air: the wind moves the vehicles downwind (ground truth), the shape stays within
a bound and nobody collides."""

import numpy as np

from flight_scenarios import four_vehicle_square_along_minus_y
from pigeonlcm import simulate

STEADY_WIND = np.array([2.0, 1.0, 0.0])  # m/s
SETTLED_AFTER_S = 5.0


def square_along_minus_y(wind=None, seed=5):
    return four_vehicle_square_along_minus_y("wind-formation", seed, 0.6, **({"wind": wind} if wind else {}))


def test_a_formation_in_steady_wind_and_gusts_is_pushed_downwind_and_keeps_its_shape():
    calm = simulate(square_along_minus_y())
    windy = simulate(
        square_along_minus_y({"steady": STEADY_WIND.tolist(), "gust_stddev": 0.8, "gust_time_constant": 1.5})
    )
    settled = windy.times > SETTLED_AFTER_S
    displacement = (windy.positions - calm.positions)[settled]  # (T, N, 3), same seed, same starts
    mean_displacement = displacement.mean(axis=(0, 1))
    downwind = STEADY_WIND / np.linalg.norm(STEADY_WIND)
    # Measured (seeds 5-7): 0.09 m mean along the wind, within 10 deg of it; a mean shift of the
    # formation's centroid of 0.10 m, never below 0.03 m.
    assert mean_displacement @ downwind > 0.05, mean_displacement
    horizontal = mean_displacement[:2]
    assert horizontal @ downwind[:2] / np.linalg.norm(horizontal) > np.cos(np.radians(30.0)), mean_displacement
    # the gusts move it too: the shift varies over the flight (measured spread 0.020-0.025 m)
    assert np.linalg.norm(displacement.mean(axis=1), axis=-1).std() > 0.01
    # bounded: the shape error stays that of calm air (the wind is common to the vehicles; measured
    # <= 0.025 m in both) and the slots are held: largest slot error measured 0.16-0.19 m in the
    # wind against 0.05-0.06 m in calm air.
    assert windy.formation_error()[settled].max() < 0.1
    slot_error = np.linalg.norm(windy.positions - windy.reference_positions, axis=-1)[settled].max()
    calm_slot_error = np.linalg.norm(calm.positions - calm.reference_positions, axis=-1)[settled].max()
    assert calm_slot_error + 0.05 < slot_error < 0.3, (calm_slot_error, slot_error)
    assert windy.metrics["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
