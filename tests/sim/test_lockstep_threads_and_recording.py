"""The lockstep step's threads and the recorded subset change the cost, never the flight: a
range-limited, lossy swarm with the safety filter gives bit-identical arrays on 1, 2 and auto
threads, and recording a subset of its vehicles gives exactly those vehicles' columns of the full
record. Bad values are refused naming the field."""

import numpy as np
import pytest

from pigeonlcm import ScenarioError, simulate
from pigeonlcm.sim.lockstep import RECORD_ARRAYS

PER_VEHICLE_ARRAYS = [name for name in RECORD_ARRAYS if name not in ("times", "obstacle_centres")]


def grid_swarm(**extra):
    count, columns = 24, 6
    offsets = [[2.5 * (i % columns), -2.5 * (i // columns), 0.0] for i in range(count)]
    scenario = {
        "name": "threads-grid",
        "duration_s": 4.0,
        "seed": 3,
        "vehicles": {"count": count},
        "formation": {"offsets": offsets, "center": {"start": [0.0, 0.0, 2.0], "velocity": [0.0, -1.0, 0.0]}},
        "topology": "ring",
        "obstacles": [{"shape": "cylinder", "center": [2.5 * k + 1.2, -6.0], "radius": 0.3} for k in range(5)],
        "wind": {"gust_stddev": 0.5},
        "network": {"range_m": 6.0, "latency_ms": 10, "jitter_ms": 5, "loss": 0.1},
        "safety": {"filter": "barrier"},
    }
    scenario.update(extra)
    return scenario


@pytest.fixture(scope="module")
def one_thread():
    return simulate(grid_swarm(threads=1))


def test_any_thread_count_gives_the_same_bits(one_thread):
    assert one_thread.network["out_of_range"] > 0 and one_thread.network["lost"] > 0
    assert one_thread.safety_totals["acted_steps"] > 0
    for threads in (2, "auto"):
        threaded = simulate(grid_swarm(), threads=threads)
        for name in RECORD_ARRAYS:
            assert np.array_equal(getattr(threaded, name), getattr(one_thread, name)), (threads, name)
        assert threaded.network == one_thread.network
        assert threaded.safety_totals == one_thread.safety_totals
        assert threaded.metrics == one_thread.metrics
    reseeded = simulate(grid_swarm(threads=2), seed=4)
    assert not np.array_equal(reseeded.positions, one_thread.positions)


def test_a_recorded_subset_is_the_full_record_sliced(one_thread):
    subset = [0, 5, 17, 23]
    recorded = simulate(grid_swarm(record_vehicles=subset))
    assert recorded.recorded_vehicles.tolist() == subset
    assert one_thread.recorded_vehicles.tolist() == list(range(24))
    assert recorded.positions.shape == (len(one_thread.times), 4, 3)
    for name in PER_VEHICLE_ARRAYS:
        assert np.array_equal(getattr(recorded, name), getattr(one_thread, name)[:, subset]), name
    assert np.array_equal(recorded.times, one_thread.times)
    assert recorded.network == one_thread.network


@pytest.mark.parametrize(
    "extra, field",
    [
        ({"threads": 0}, "threads"),
        ({"threads": "many"}, "threads"),
        ({"threads": 65}, "threads"),
        ({"record_vehicles": [3, 2]}, "record_vehicles[1]"),
        ({"record_vehicles": [24]}, "record_vehicles[0]"),
        ({"record_vehicles": []}, "record_vehicles"),
    ],
)
def test_bad_values_name_the_field(extra, field):
    with pytest.raises(ScenarioError) as error:
        simulate(grid_swarm(**extra))
    assert error.value.path == field
