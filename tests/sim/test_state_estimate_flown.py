"""The onboard state estimate in the lockstep simulator: `sensors.estimator: kalman` (the default)
flies the law on the filtered state, `none` on the raw samples; judged from the plant's ground
truth. The filter's own error bounds are cpp/sim/tests/test_state_estimator.cpp."""

import numpy as np
import pytest

from pigeonlcm import Scenario, ScenarioError, simulate
from pigeonlcm.experiments.run_metrics import integrated_squared_jerk


def cruise(estimator=None, profile=None):
    """Two vehicles holding a line abreast while the formation cruises at 1 m/s, sensor noise on."""
    sensors = {}
    if estimator is not None:
        sensors["estimator"] = estimator
    if profile is not None:
        sensors["profile"] = profile
    return Scenario.from_dict(
        {
            "name": "estimator-cruise",
            "duration_s": 20.0,
            "seed": 2,
            "vehicles": {"count": 2, "initial_positions": [[-1.5, 0.0, 2.0], [1.5, 0.0, 2.0]]},
            "formation": {
                "offsets": [[-1.5, 0.0, 0.0], [1.5, 0.0, 0.0]],
                "center": {"start": [0.0, 0.0, 2.0], "velocity": [0.0, -1.0, 0.0], "start_time_s": 2.0},
            },
            "topology": "complete",
            "sensors": sensors,
        }
    )


def jerk_and_slot_error(scenario):
    result = simulate(scenario)
    settled = result.times > 5.0
    jerk = integrated_squared_jerk(result.times[settled], result.velocities[settled])
    slot_error = np.linalg.norm(result.positions[settled] - result.reference_positions[settled], axis=2)
    return jerk, float(np.sqrt(np.mean(slot_error**2)))


def test_the_law_flies_smoother_and_as_close_to_its_slot_on_the_estimate():
    raw_jerk, raw_error = jerk_and_slot_error(cruise("none"))
    jerk, error = jerk_and_slot_error(cruise())  # kalman, the default
    print(f"squared jerk {jerk:.0f} (raw samples {raw_jerk:.0f}); RMS slot error {error:.4f} m (raw {raw_error:.4f} m)")
    assert jerk < 0.5 * raw_jerk
    assert error < 1.5 * raw_error + 0.005


def test_the_rtk_profile_is_quieter_than_the_default():
    default_jerk, _ = jerk_and_slot_error(cruise("none"))
    rtk_jerk, _ = jerk_and_slot_error(cruise("none", "rtk"))
    assert rtk_jerk < default_jerk


def test_a_bad_estimator_or_profile_is_named():
    with pytest.raises(ScenarioError, match="sensors.estimator"):
        cruise("ekf")
    with pytest.raises(ScenarioError, match="sensors.profile"):
        cruise(None, "gps")
