"""The flight summary reads a long log in memory that does not grow with it: the metrics are the
core's, accumulated over every ground-truth sample as the log is read, and the stored record stays
within the scenario's record_budget_mb (every stride-th sample and the last). On synthetic logs of
eight vehicles (ground truth at 50 Hz, telemetry at 20 Hz each): the metrics with a small budget
are those of every sample, and reading a log twice as long takes no more memory, unlike reading it
with a budget that holds all of it."""

from __future__ import annotations

import math
import tracemalloc

import numpy as np
import pytest

from pigeonlcm.analysis.record_metrics import core_record_metrics
from pigeonlcm.messages.event_log import LogWriter
from pigeonlcm.messages.sized import sized_message
from pigeonlcm.runtime.flight_log import flight_result, read_flight_log
from pigeonlcm.scenario import Scenario

pigeon_msgs = pytest.importorskip("pigeon_msgs")

VEHICLES = 8
START_US = 1_700_000_000_000_000
SPACING_M = 1.0
POLE = (1.5, -4.0)


def offsets():
    return [[SPACING_M * (i % 4), -SPACING_M * (i // 4), 0.0] for i in range(VEHICLES)]


def scenario(budget_mb):
    return Scenario.from_dict(
        {
            "name": "long-synthetic",
            "duration_s": 600.0,
            "vehicles": {"count": VEHICLES, "initial_positions": [[x, y, 2.0] for x, y, _ in offsets()]},
            "formation": {"offsets": offsets(), "center": {"start": [0.0, 0.0, 2.0], "velocity": [0.0, -0.2, 0.0]}},
            "obstacles": [{"shape": "cylinder", "center": list(POLE), "radius": 0.3}],
            "record_budget_mb": budget_mb,
        }
    )


def positions_at(t):
    """The grid flying along -y, each vehicle wobbling in its own phase (the pairs close in and part)."""
    grid = np.array(offsets()) + [0.0, -0.2 * t, 2.0]
    phase = np.arange(VEHICLES)
    grid[:, 0] += 0.3 * np.sin(0.7 * t + phase)
    grid[:, 1] += 0.2 * np.cos(1.3 * t + 2 * phase)
    return grid


def write_long_log(path, seconds):
    ground_truth_t, telemetry_t = pigeon_msgs.ground_truth_t, pigeon_msgs.controller_telemetry_t
    truth = sized_message(ground_truth_t, vehicle_count=VEHICLES)
    telemetry = [sized_message(telemetry_t, vehicle_count=VEHICLES, visible_obstacle_count=0) for _ in range(VEHICLES)]
    with LogWriter(str(path)) as writer:
        for index in range(int(seconds * 50) + 1):
            t = index / 50
            positions = positions_at(t)
            reference = np.array(offsets()) + [0.0, -0.2 * t, 2.0]
            utime = START_US + index * 20_000
            truth.utime, truth.sequence, truth.flight_time, truth.flight_state = utime, index, t, 1
            truth.position = positions.tolist()
            truth.velocity = [[0.0, -0.2, 0.0]] * VEHICLES
            truth.reference_position = reference.tolist()
            truth.obstacle_clearance = (np.hypot(*(positions[:, :2] - POLE).T) - 0.3).tolist()
            writer.write("GROUND_TRUTH", truth.encode(), utime)
            if index % 5 in (0, 2):  # telemetry at 20 Hz, logged a little after the ground truth of its time
                for vehicle, message in enumerate(telemetry):
                    message.utime, message.vehicle_id, message.sequence = utime, vehicle, message.sequence + 1
                    message.flight_time, message.mode = t, 1
                    message.detected_obstacle_count = int(abs(positions[vehicle, 1] - POLE[1]) < 2.0)
                    message.neighbour_age = [0.02 + 0.001 * ((index + other) % 7) for other in range(VEHICLES)]
                    writer.write(f"TELEMETRY_{vehicle}", message.encode(), utime + 300 + vehicle)


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    directory = tmp_path_factory.mktemp("long-logs")
    written = {}
    for seconds in (30, 60):
        written[seconds] = directory / f"flight-{seconds}.lcmlog"
        write_long_log(written[seconds], seconds)
    return written


def test_a_small_budget_keeps_every_stride_th_sample_and_the_metrics_of_every_sample(logs):
    full = read_flight_log(str(logs[30]), VEHICLES, scenario=scenario(1000.0))
    small = read_flight_log(str(logs[30]), VEHICLES, scenario=scenario(0.12))
    assert full.stored_sample_stride == 1 and len(full.times) == full.ground_truth_samples == 1501
    stride = small.stored_sample_stride
    assert stride >= 16 and small.ground_truth_samples == 1501
    assert small.positions.nbytes <= 0.12e6 / 4  # positions are 3 of the row's 13 + 9 + 3 numbers a vehicle
    kept = np.r_[np.arange(0, 1501, stride), [1500] if 1500 % stride else []].astype(int)
    assert np.array_equal(small.times, full.times[kept])
    assert np.array_equal(small.positions, full.positions[kept])
    assert np.array_equal(small.held_telemetry["detected"], full.held_telemetry["detected"][kept])

    # The accumulated metrics of every sample: the same with either budget, and the core's
    # record_metrics() of the whole arrays, to the bit.
    batch = core_record_metrics(
        full.times,
        full.positions,
        full.velocities,
        full.reference_positions,
        full.obstacle_clearances,
        full.held_telemetry["detected"].astype(np.int32),
        full.held_telemetry["collision"].astype(np.int32),
        vehicle_radius=scenario(1.0).vehicle_radius(),
    )
    for name, value in batch.items():
        for metrics in (full.metrics["all"], small.metrics["all"]):
            if isinstance(value, np.ndarray):
                assert np.array_equal(metrics[name], value), name
            else:
                assert metrics[name] == value, name
    assert batch["avoided"] and 0.0 < batch["min_inter_vehicle_distance_m"] < SPACING_M
    # What the stored samples alone give differs (the closest approaches fall between them).
    assert core_record_metrics(small.times, small.positions, small.velocities, small.reference_positions)[
        "min_inter_vehicle_distance_m"
    ] != pytest.approx(batch["min_inter_vehicle_distance_m"], abs=1e-6)
    result = flight_result(small, scenario(0.12))
    assert result.metrics["min_inter_vehicle_distance_m"] == batch["min_inter_vehicle_distance_m"]
    assert result.stored_sample_stride == stride


def peak_reading(path, budget_mb):
    tracemalloc.start()
    try:
        flight = read_flight_log(str(path), VEHICLES, scenario=scenario(budget_mb))
        return tracemalloc.get_traced_memory()[1], flight
    finally:
        tracemalloc.stop()


def test_reading_a_log_twice_as_long_takes_no_more_memory_within_the_budget(logs):
    peak_reading(logs[30], 0.12)  # the first reading's imports and caches
    short_peak, short = peak_reading(logs[30], 0.12)
    long_peak, long = peak_reading(logs[60], 0.12)
    assert long.ground_truth_samples == 2 * short.ground_truth_samples - 1
    assert long.stored_sample_stride == 2 * short.stored_sample_stride
    # 1500 more samples of 8 vehicles would be 1500 x 8 x 25 x 8 B = 2.4 MB held at full rate; the
    # peak moves by a few budgets with where in the record's thinning the log ends
    assert long_peak - short_peak < 0.5e6, (short_peak, long_peak)
    assert math.isfinite(long.metrics["all"]["min_obstacle_clearance_m"])

    # Held whole (a budget larger than the log), the longer log does take that much more.
    short_whole, _ = peak_reading(logs[30], 1000.0)
    long_whole, _ = peak_reading(logs[60], 1000.0)
    assert long_whole - short_whole > 2e6, (short_whole, long_whole)


def test_a_held_stream_stays_bounded_without_times_asked():
    """Telemetry of a flight whose ground truth stopped: the values waiting for a time to be asked
    stay at HELD_PENDING_LIMIT, the oldest becoming the held value; asked later, the newest of
    those up to the time is given."""
    from pigeonlcm.runtime.flight_tracks import HELD_PENDING_LIMIT, HeldValue

    held = HeldValue(np.zeros(1))
    for index in range(3 * HELD_PENDING_LIMIT):
        held.add(index * 0.05, np.array([float(index)]))
    assert held.waiting == HELD_PENDING_LIMIT
    assert held.at(-1.0)[0] == 2 * HELD_PENDING_LIMIT - 1  # the newest dropped from the wait
    assert held.at(0.05 * (3 * HELD_PENDING_LIMIT - 1))[0] == 3 * HELD_PENDING_LIMIT - 1
