"""Metrics on synthetic trajectories whose answers are known by construction: crafted contacts are
counted as episodes, a crafted recovery time is found, the shape error ignores a common offset,
and the success rule follows its three conditions."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pigeonlcm.analysis.metrics import (
    METRIC_KEYS,
    compute_metrics,
    count_episodes,
    format_metrics_table,
    formation_error,
    minimum_pair_distances,
    pairwise_distances,
    recovery_time,
)

RATE = 50.0


def timeline(duration: float) -> np.ndarray:
    return np.arange(int(round(duration * RATE)) + 1) / RATE


def square_run(duration: float = 20.0, vehicle_count: int = 4):
    """Vehicles sitting exactly on their slots of a 5 m square moving along -y at 0.5 m/s."""
    times = timeline(duration)
    angles = 2 * math.pi * np.arange(vehicle_count) / vehicle_count
    offsets = np.column_stack([3.5 * np.cos(angles), 3.5 * np.sin(angles), np.zeros(vehicle_count)])
    centre = np.column_stack([np.zeros_like(times), -0.5 * times, np.full_like(times, 2.0)])
    reference = centre[:, None, :] + offsets[None, :, :]
    velocities = np.zeros_like(reference)
    velocities[..., 1] = -0.5
    return times, reference.copy(), velocities, reference


def metrics_of(times, positions, velocities, reference, **keywords):
    return compute_metrics(times, positions, velocities, reference, **keywords)


def test_perfect_formation_without_obstacles():
    times, positions, velocities, reference = square_run()
    metrics = metrics_of(times, positions, velocities, reference)
    assert tuple(metrics) == METRIC_KEYS
    assert metrics["min_inter_vehicle_distance_m"] == pytest.approx(3.5 * math.sqrt(2))
    assert metrics["min_obstacle_clearance_m"] is None
    assert metrics["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
    assert metrics["final_formation_error_m"] == pytest.approx(0.0, abs=1e-12)
    assert metrics["formation_recovery_time_s"] is None and metrics["formation_recovered"] is None
    assert metrics["max_speed_mps"] == pytest.approx(0.5)
    assert metrics["success"] is True
    json.dumps(metrics)  # JSON-ready as it is


def test_common_offset_is_not_a_shape_error():
    times, positions, velocities, reference = square_run()
    shifted = positions + np.array([3.0, -1.0, 0.5])  # delta(t) of Definition 1
    np.testing.assert_allclose(formation_error(shifted, reference), 0.0, atol=1e-12)


def test_known_shape_error():
    times, positions, velocities, reference = square_run(vehicle_count=4)
    positions[:, 0, 0] += 0.4  # one vehicle 0.4 m out of place
    # e_0 = 0.4 (1 - 1/4) = 0.3 along x, e_j = -0.1 for the three others: RMS sqrt((0.09 + 3 * 0.01) / 4).
    np.testing.assert_allclose(formation_error(positions, reference), math.sqrt(0.12 / 4))
    metrics = metrics_of(times, positions, velocities, reference)
    assert metrics["final_formation_error_m"] == pytest.approx(math.sqrt(0.03))


@settings(max_examples=50, deadline=None)
@given(st.floats(-100, 100), st.floats(-100, 100), st.floats(-10, 10), st.floats(0, 2 * math.pi))
def test_shape_error_ignores_translation_and_is_a_length(dx, dy, dz, angle):
    rng = np.random.default_rng(0)
    reference = rng.normal(size=(5, 3, 3))
    positions = reference + rng.normal(scale=0.3, size=reference.shape)
    base = formation_error(positions, reference)
    np.testing.assert_allclose(formation_error(positions + np.array([dx, dy, dz]), reference), base, atol=1e-9)
    rotation = np.array([[math.cos(angle), -math.sin(angle), 0], [math.sin(angle), math.cos(angle), 0], [0, 0, 1]])
    np.testing.assert_allclose(formation_error(positions @ rotation.T, reference @ rotation.T), base, atol=1e-9)


def test_crafted_vehicle_collisions_are_counted_as_episodes():
    times = timeline(10.0)
    positions = np.zeros((len(times), 2, 3))
    positions[:, 1, 0] = 3.0
    # Two separate contacts (centres 0.3 m apart < 2 x 0.25 m) and one near miss at 0.6 m.
    positions[(times >= 2.0) & (times < 2.5), 1, 0] = 0.3
    positions[(times >= 5.0) & (times < 5.2), 1, 0] = 0.3
    positions[(times >= 8.0) & (times < 8.5), 1, 0] = 0.6
    velocities = np.zeros_like(positions)
    metrics = metrics_of(times, positions, velocities, positions)
    assert metrics["collisions"]["vehicle_vehicle"] == 2
    assert metrics["min_inter_vehicle_distance_m"] == pytest.approx(0.3)
    assert metrics["success"] is False
    # With a smaller vehicle radius none of them is a contact.
    assert metrics_of(times, positions, velocities, positions, vehicle_radius=0.1)["collisions"]["vehicle_vehicle"] == 0


def test_crafted_obstacle_contacts_are_counted_per_vehicle():
    times = timeline(10.0)
    positions = np.zeros((len(times), 2, 3))
    positions[:, 1, 0] = 5.0
    clearances = np.full((len(times), 2), 3.0)
    clearances[(times >= 1.0) & (times < 2.0), 0] = 0.1  # vehicle 0 grazes an obstacle once
    clearances[(times >= 1.5) & (times < 1.7), 1] = -0.2  # vehicle 1 goes inside one ...
    clearances[(times >= 6.0) & (times < 6.1), 1] = 0.2  # ... and later touches again
    metrics = metrics_of(times, positions, np.zeros_like(positions), positions, obstacle_clearances=clearances)
    assert metrics["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 3}
    assert metrics["min_obstacle_clearance_m"] == pytest.approx(-0.2)
    assert metrics["success"] is False


def test_episode_counting():
    assert count_episodes(np.array([True, True, False, True])) == 2
    assert count_episodes(np.array([False, False])) == 0
    assert count_episodes(np.array([[True, False], [True, True], [False, True]])) == 2
    assert count_episodes(np.zeros((0, 3), bool)) == 0
    assert count_episodes(np.array([True, False]), previous=np.array(True)) == 0


def test_contacts_are_counted_across_blocks_of_a_large_swarm():
    """A swarm large enough that the pairs are processed in several blocks of samples."""
    vehicle_count, sample_count = 600, 40  # 179700 pairs: about 5 samples per block
    times = np.arange(sample_count) / RATE
    grid = np.stack(np.meshgrid(np.arange(30), np.arange(20)), axis=-1).reshape(-1, 2) * 2.0
    positions = np.zeros((sample_count, vehicle_count, 3))
    positions[:, :, :2] = grid
    positions[10:25, 1, :2] = grid[0] + [0.1, 0.0]  # one contact spanning several blocks
    positions[30:32, 7, :2] = grid[8] + [0.0, 0.2]  # and a second, short one
    metrics = compute_metrics(times, positions, np.zeros_like(positions), positions)
    assert metrics["collisions"]["vehicle_vehicle"] == 2
    assert metrics["min_inter_vehicle_distance_m"] == pytest.approx(0.1)
    np.testing.assert_allclose(minimum_pair_distances(positions)[[0, 12, 31]], [2.0, 0.1, 0.2])


def test_pairwise_distances_order():
    positions = np.array([[[0, 0, 0], [3, 0, 0], [0, 4, 0]]], dtype=float)
    np.testing.assert_allclose(pairwise_distances(positions), [[3.0, 4.0, 5.0]])


def avoidance_run(recover_at: float, avoidance_end: float = 10.0, duration: float = 20.0):
    """Four vehicles whose shape error is 1 m until recover_at (after avoidance_end), 0.05 m after;
    vehicle 2 sees an obstacle from 5 s until avoidance_end."""
    times, positions, velocities, reference = square_run(duration)
    bump = np.where(times < recover_at, 1.0, 0.05)
    # e_0 = +3b/4 x, e_1..3 = -b/4 x for a displacement b of vehicle 0: RMS = b sqrt(3)/4.
    positions[:, 0, 0] += bump * 4 / math.sqrt(3)
    detected = np.zeros((len(times), 4), dtype=int)
    detected[(times >= 5.0) & (times < avoidance_end), 2] = 1
    return times, positions, velocities, reference, detected


def test_crafted_recovery_time_is_found():
    times, positions, velocities, reference, detected = avoidance_run(recover_at=12.5)
    np.testing.assert_allclose(formation_error(positions, reference)[times > 13], 0.05)
    metrics = metrics_of(times, positions, velocities, reference, detected_obstacles=detected)
    assert metrics["formation_recovery_time_s"] == pytest.approx(2.5, abs=1.0 / RATE)
    assert metrics["formation_recovered"] is True
    assert metrics["final_formation_error_m"] == pytest.approx(0.05)
    assert metrics["success"] is True


def test_recovery_counts_only_a_stretch_that_holds_for_the_hold_time():
    times, positions, velocities, reference, detected = avoidance_run(recover_at=14.0)
    # A 0.5 s dip under the threshold at 11 s is not a recovery.
    dip = (times >= 11.0) & (times < 11.5)
    positions[dip, 0, 0] = reference[dip, 0, 0]
    metrics = metrics_of(times, positions, velocities, reference, detected_obstacles=detected)
    assert metrics["formation_recovery_time_s"] == pytest.approx(4.0, abs=1.0 / RATE)


def test_collision_avoidance_also_counts_as_avoidance():
    times, positions, velocities, reference, detected = avoidance_run(recover_at=12.0, avoidance_end=11.0)
    metrics = metrics_of(times, positions, velocities, reference, collision_active=detected)
    assert metrics["formation_recovery_time_s"] == pytest.approx(1.0, abs=1.0 / RATE)


def test_never_recovering_is_null_and_flagged():
    times, positions, velocities, reference, detected = avoidance_run(recover_at=math.inf)
    metrics = metrics_of(times, positions, velocities, reference, detected_obstacles=detected)
    assert metrics["formation_recovery_time_s"] is None
    assert metrics["formation_recovered"] is False
    assert metrics["success"] is False


def test_recovery_must_be_seen_to_hold_before_the_end():
    times, positions, velocities, reference, detected = avoidance_run(recover_at=19.5, duration=20.0)
    metrics = metrics_of(times, positions, velocities, reference, detected_obstacles=detected)
    assert metrics["formation_recovered"] is False
    assert metrics["formation_recovery_time_s"] is None and metrics["success"] is False


def test_avoidance_still_active_at_the_end_is_not_a_recovery():
    times = np.linspace(0.0, 5.0, 251)
    error = np.zeros_like(times)
    active = times > 4.0
    assert recovery_time(times, error, active, 0.2, 1.0) == (None, False, None)
    assert recovery_time(times, error, np.zeros_like(active), 0.2, 1.0) == (None, None, None)


def test_already_in_shape_when_avoidance_ends_recovers_at_once():
    times, positions, velocities, reference, detected = avoidance_run(recover_at=0.0)
    metrics = metrics_of(times, positions, velocities, reference, detected_obstacles=detected)
    assert metrics["formation_recovery_time_s"] == 0.0


def test_final_error_decides_success():
    times, positions, velocities, reference = square_run()
    positions[:, 0, 0] += 0.3 * 4 / math.sqrt(3)  # RMS shape error 0.3 m
    metrics = metrics_of(times, positions, velocities, reference)
    assert metrics["final_formation_error_m"] == pytest.approx(0.3)
    assert metrics["success"] is False


def test_max_speed_and_shape_checks():
    times, positions, velocities, reference = square_run()
    velocities[100, 2] = [3.0, 4.0, 0.0]
    assert metrics_of(times, positions, velocities, reference)["max_speed_mps"] == pytest.approx(5.0)
    with pytest.raises(ValueError, match="positions"):
        compute_metrics(times, positions[:, :, :2], velocities, reference)
    with pytest.raises(ValueError, match="velocities"):
        compute_metrics(times, positions, velocities[:-1], reference)


def test_single_vehicle_has_no_inter_vehicle_distance():
    times, positions, velocities, reference = square_run(vehicle_count=1)
    metrics = metrics_of(times, positions, velocities, reference)
    assert metrics["min_inter_vehicle_distance_m"] is None
    assert metrics["collisions"]["vehicle_vehicle"] == 0


def test_metrics_table():
    times, positions, velocities, reference = square_run()
    table = format_metrics_table(metrics_of(times, positions, velocities, reference))
    lines = table.splitlines()
    assert any(line.startswith("collisions.vehicle_vehicle") and line.endswith(" 0") for line in lines)
    assert any(line.startswith("success") and line.endswith("yes") for line in lines)
    assert any(line.startswith("formation_recovery_time_s") and line.endswith("-") for line in lines)
