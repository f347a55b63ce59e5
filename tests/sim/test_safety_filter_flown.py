"""The barrier safety filter flown in the lockstep simulator, judged from the plant's ground truth:
pairs head-on and crossing at v_max with the law's repulsion off (k2d = 0) keep the separation, a
formation whose reference runs through a wall of poles stops short of it with the law's obstacle
steering off (k3d = 0), and random forests fly without collision. Each flight is also flown without
the filter, which must collide, so the filter is what passes the test."""

import math

import numpy as np
import pytest

from antipodal_swap import antipodal_swap_scenario, swap_starts
from pigeonlcm import simulate
from pigeonlcm.experiments.forest import FOREST_FORMATIONS, forest_specs, run_forests, summarise_forests

SEPARATION = 0.8  # m, the filter's default, centre to centre
CLEARANCE = 0.4  # m, the filter's default, centre to surface
TOLERANCE = 0.05  # m, what the issue allows below either


def pair(offsets, starts, safety, seed=1):
    """Two vehicles whose formation slots are across from where they start, so the formation term
    flies them at each other at v_max; k2d = 0 turns the law's own repulsion off."""
    return simulate(
        {
            "name": "pair",
            "duration_s": 14.0,
            "seed": seed,
            "vehicles": {"count": 2, "initial_positions": starts},
            "formation": {"offsets": offsets, "center": {"start": [0.0, 0.0, 2.0]}},
            "gains": {"k2d": 0.0},
            "safety": {"filter": safety},
        }
    )


HEAD_ON = ([[-5.0, 0.0, 0.0], [5.0, 0.0, 0.0]], [[5.0, 0.0, 2.0], [-5.0, 0.0, 2.0]])
CROSSING = ([[5.0, 0.0, 0.0], [0.0, 5.0, 0.0]], [[-5.0, 0.0, 2.0], [0.0, -5.0, 2.0]])


@pytest.mark.parametrize("geometry", [HEAD_ON, CROSSING], ids=["head-on", "crossing"])
def test_a_pair_at_v_max_without_repulsion_keeps_the_separation(geometry):
    offsets, starts = geometry
    unfiltered = pair(offsets, starts, "none")
    assert unfiltered.metrics["collisions"]["vehicle_vehicle"] >= 1  # the law alone, k2d = 0, collides
    filtered = pair(offsets, starts, "barrier")
    speeds = np.linalg.norm(filtered.velocities, axis=-1)
    assert speeds.max() >= 1.9  # they did fly at v_max (2 m/s) toward each other
    assert filtered.metrics["min_inter_vehicle_distance_m"] >= SEPARATION - TOLERANCE
    assert filtered.metrics["collisions"]["vehicle_vehicle"] == 0
    assert filtered.metrics["safety_active_share"] > 0.0


def wall_of_poles(safety, heading_rad):
    """Four vehicles in a line fly along heading_rad at 1 m/s; 10 m ahead stands a wall of poles
    (radius 0.3 m, 0.9 m apart: gaps no vehicle fits through with 0.4 m clearance)."""
    along = np.array([math.cos(heading_rad), math.sin(heading_rad)])
    across = np.array([-along[1], along[0]])
    poles = [
        {"shape": "cylinder", "center": [float(c) for c in 10.0 * along + 0.9 * k * across], "radius": 0.3}
        for k in range(-8, 9)
    ]
    result = simulate(
        {
            "name": "wall",
            "duration_s": 25.0,
            "vehicles": {"count": 4},
            "formation": {
                "shape": "line",
                "spacing_m": 2.0,
                "center": {"start": [0.0, 0.0, 2.0], "velocity": [along[0], along[1], 0.0], "start_time_s": 2.0},
            },
            "obstacles": poles,
            "gains": {"k3d": 0.0},
            "safety": {"filter": safety},
        }
    )
    travelled = result.positions[:, :, 0] * along[0] + result.positions[:, :, 1] * along[1]
    return result, float(travelled.max())


@pytest.mark.parametrize("heading_deg", [0.0, 127.0])
def test_a_reference_through_a_wall_of_poles_stops_short_of_it(heading_deg):
    unfiltered, unfiltered_farthest = wall_of_poles("none", math.radians(heading_deg))
    assert unfiltered.metrics["collisions"]["vehicle_obstacle"] >= 1
    assert unfiltered_farthest > 10.5  # the law alone, blind to the poles, flies through the wall
    filtered, farthest = wall_of_poles("barrier", math.radians(heading_deg))
    assert filtered.metrics["collisions"]["vehicle_obstacle"] == 0
    assert filtered.metrics["min_obstacle_clearance_m"] >= CLEARANCE - TOLERANCE
    assert farthest < 10.0 - 0.3  # short of the line of the poles' near faces
    assert farthest > 7.0  # and it did fly up to the wall, not stop at the start


def test_nothing_near_leaves_the_flight_unchanged():
    """Two vehicles far apart with no obstacle: the filter never acts, so the flight is the law's,
    bit for bit."""
    offsets, starts = [[-4.0, 0.0, 0.0], [4.0, 0.0, 0.0]], [[-4.0, 0.0, 2.0], [4.0, 0.0, 2.0]]
    unfiltered = pair(offsets, starts, "none")
    filtered = pair(offsets, starts, "barrier")
    assert filtered.metrics["safety_active_share"] == 0.0
    assert np.array_equal(filtered.positions, unfiltered.positions)
    assert np.array_equal(filtered.commanded_accelerations, unfiltered.commanded_accelerations)


def antipodal_swap(safety, seed, network=None):
    """Sixteen vehicles swapping across a circle of radius 6 m through its centre, k2d = 0."""
    scenario = {**antipodal_swap_scenario(), "seed": seed, "safety": {"filter": safety}}
    if network is not None:
        scenario["network"] = network
    return simulate(scenario), np.asarray(swap_starts())


@pytest.mark.parametrize("seed", [1, 2])
def test_sixteen_vehicles_swapping_through_the_centre_pass_without_touching(seed):
    unfiltered, _ = antipodal_swap("none", seed)
    assert unfiltered.metrics["collisions"]["vehicle_vehicle"] >= 10  # the law alone, k2d = 0, piles up
    filtered, starts = antipodal_swap("barrier", seed)
    assert filtered.metrics["min_inter_vehicle_distance_m"] >= SEPARATION - TOLERANCE
    assert filtered.positions[:, :, 2].min() > 1.5  # no vertical escape toward the ground
    # Everyone got through the crowd to the far side: no deadlock at the centre.
    assert np.linalg.norm(filtered.positions[-1, :, :2] + starts[:, :2], axis=-1).max() < 0.5


def test_sixteen_vehicles_swapping_with_network_delays_mostly_keep_the_separation():
    """With 20 ms of latency and 10 ms of jitter the crowd at the centre cannot always be kept to the
    separation (docs/safety-filter.md, Limits): over seeds 1-100, 4 flights came within it, the
    closest at 0.686 m. Before pairs closing at a shallow angle were credited less braking, 59 of
    those 100 did, and two touched (0.42 m)."""
    delayed = {"latency_ms": 20.0, "jitter_ms": 10.0}
    closest = [
        antipodal_swap("barrier", seed, delayed)[0].metrics["min_inter_vehicle_distance_m"] for seed in range(1, 21)
    ]
    assert min(closest) >= 0.6, closest
    assert sum(distance < SEPARATION - TOLERANCE for distance in closest) <= 3, closest


def check_forest_rows(rows):
    for row in rows:
        assert row["vehicle_vehicle"] == 0 and row["vehicle_obstacle"] == 0, row
        assert row["min_distance_m"] >= SEPARATION - TOLERANCE, row
        assert row["min_clearance_m"] >= CLEARANCE - TOLERANCE, row


def test_one_forest_of_each_formation_flies_without_collision():
    specs = forest_specs(len(FOREST_FORMATIONS), first_seed=101)
    rows = run_forests(specs, filters=("barrier",), jobs=2)
    assert {row["name"].split("-")[1].rstrip("0123456789") for row in rows} == set(FOREST_FORMATIONS)
    check_forest_rows(rows)


@pytest.mark.slow
def test_two_hundred_random_forests_fly_without_collision():
    """>= 200 forests: five formations of 4-12 vehicles, seven headings, the paper's gains and random
    gains within 50 % of them, noise and wind on; with the filter none collides, and the time to
    cross grows by at most 20 % over the law alone."""
    specs = forest_specs(210, first_seed=1)
    rows = run_forests(specs, filters=("none", "barrier"), jobs=2)
    filtered = [row for row in rows if row["safety"] == "barrier"]
    check_forest_rows(filtered)
    summary = summarise_forests(rows)
    assert summary["none"]["flights_with_collision"] > 0  # the forests are hard for the law alone
    assert summary["barrier"]["not_crossed"] == 0
    assert summary["barrier"]["mean_crossing_time_s"] <= 1.2 * summary["none"]["mean_crossing_time_s"]
    assert len({spec.heading_deg for spec in specs}) >= 3
    assert any(spec.gains for spec in specs) and any(not spec.gains for spec in specs)


@pytest.mark.slow
def test_the_network_fault_matrix_flies_without_collision():
    """The four- and ten-vehicle scenarios with the filter over loss 0/10/30/50 % x latency
    0/50/100/200 ms: no collision, separation and clearance kept."""
    from conftest import SCENARIOS
    from pigeonlcm import Scenario
    from pigeonlcm.experiments.tasks import run_tasks

    tasks = []
    for name in ("four-square-static", "ten-triangle-static"):
        base = Scenario.from_file(SCENARIOS / f"{name}.yaml").to_dict()
        for loss in (0.0, 0.1, 0.3, 0.5):
            for latency in (0, 50, 100, 200):
                data = {**base, "name": f"{name}-{loss}-{latency}", "safety": {"filter": "barrier"}}
                data["network"] = {**base["network"], "loss": loss, "latency_ms": latency}
                tasks.append((data, 1, False))
    for (data, _, _), (metrics, _) in zip(tasks, run_tasks(tasks, jobs=2)):
        assert metrics["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}, data["name"]
        assert metrics["min_inter_vehicle_distance_m"] >= SEPARATION - TOLERANCE, data["name"]
        assert metrics["min_obstacle_clearance_m"] >= CLEARANCE - TOLERANCE, data["name"]
