"""The barrier safety filter flown in the lockstep simulator, judged from the plant's ground truth:
pairs head-on and crossing at v_max with the law's repulsion off (k2d = 0) keep the separation, a
formation whose reference runs through a wall of poles stops short of it with the law's obstacle
steering off (k3d = 0), sixteen vehicles swapping through one point keep the separation, a vehicle
frozen in a failsafe (among poles or mid-crowd) or flying with its filter off is avoided with the
separation, a contact flight of the fault matrix keeps its poles, and random forests and the fault
matrix fly without contact.
Each flight is also flown without the filter, which must collide, so the filter is what passes."""

import math

import numpy as np
import pytest

from antipodal_swap import antipodal_swap_scenario, swap_starts
from pigeonlcm import simulate
from pigeonlcm._core import SafetyParameters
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


def test_sixteen_vehicles_swapping_with_network_delays_keep_the_separation():
    """With 20 ms of latency and 10 ms of jitter, the crowd at the centre keeps the separation: each
    vehicle veers right of the neighbours it is headed into, so the crowd turns like a roundabout
    (docs/safety-filter.md, "Crowds"). Without that bias 4 of seeds 1-100 came within it (0.686 m)."""
    delayed = {"latency_ms": 20.0, "jitter_ms": 10.0}
    closest = [
        antipodal_swap("barrier", seed, delayed)[0].metrics["min_inter_vehicle_distance_m"] for seed in range(1, 21)
    ]
    assert min(closest) >= SEPARATION - TOLERANCE, closest


@pytest.mark.slow
@pytest.mark.parametrize("latency_ms", [0.0, 20.0, 50.0])
def test_a_hundred_swaps_keep_the_separation(latency_ms):
    """Seeds 1-100 at each latency (jitter half of it): no flight below the separation - 0.05 m,
    and every vehicle reaches the far side (no deadlock)."""
    from pigeonlcm.experiments.tasks import run_tasks

    network = {"latency_ms": latency_ms, "jitter_ms": latency_ms / 2.0} if latency_ms else None
    tasks = []
    for seed in range(1, 101):
        scenario = {**antipodal_swap_scenario(), "seed": seed, "safety": {"filter": "barrier"}}
        if network is not None:
            scenario["network"] = network
        tasks.append((scenario, seed, False))
    closest = {}
    for (_, seed, _), (metrics, _) in zip(tasks, run_tasks(tasks, jobs=2)):
        closest[seed] = metrics["min_inter_vehicle_distance_m"]
        assert metrics["final_formation_error_m"] < 0.2, (seed, metrics["final_formation_error_m"])
    below = {seed: distance for seed, distance in closest.items() if distance < SEPARATION - TOLERANCE}
    assert not below, below


def closest_to(result, vehicle):
    """The smallest centre distance between vehicle and any other over the run (ground truth)."""
    positions = result.positions
    distances = np.linalg.norm(positions - positions[:, vehicle : vehicle + 1, :], axis=-1)
    return float(np.delete(distances, vehicle, axis=1).min())


def assert_held_still_where_braking_stopped_it(result, vehicle, at_s, settled_s=4.0):
    """A failsafe holds where braking from its start stops the vehicle: from settled_s after at_s on
    it is still, within its braking distance (at the filter's own braking deceleration, from its speed
    at at_s, ground truth) of where it froze, and it never went farther than that point: it did not
    overshoot a hold point and fly back to it."""
    safety = SafetyParameters()
    braking = safety.braking_share * safety.max_acceleration
    start = int(np.searchsorted(result.times, at_s))
    frozen_at = result.positions[start, vehicle, :2]
    speed = float(np.linalg.norm(result.velocities[start, vehicle, :2]))
    held = result.positions[result.times >= at_s + settled_s, vehicle, :2]
    assert np.ptp(held, axis=0).max() < 0.1  # still
    held_from_freeze = float(np.linalg.norm(held.mean(axis=0) - frozen_at))
    assert held_from_freeze <= speed**2 / (2.0 * braking) + 0.1, (held_from_freeze, speed)
    farthest = float(np.linalg.norm(result.positions[start:, vehicle, :2] - frozen_at, axis=-1).max())
    assert farthest <= held_from_freeze + 0.2, (farthest, held_from_freeze)


def test_a_vehicle_frozen_in_a_failsafe_is_avoided_with_the_separation():
    """Fig. 11's triangle (tuned gains, the law's repulsion off) with vehicle 2 frozen in a failsafe
    among the poles at t = 30 s: it holds still where braking stops it, avoids no one, and says so.
    The others, flying the formation on, run into it without the filter; with it, they keep the
    separation from it, and the poles keep their clearance."""
    from conftest import SCENARIOS
    from pigeonlcm import Scenario

    base = Scenario.from_file(SCENARIOS / "ten-triangle-static.yaml").tuned().to_dict()
    base["gains"] = {**base["gains"], "k2d": 0.0}
    fault = [{"vehicle": 2, "kind": "failsafe_hold", "at_s": 30.0}]
    unfiltered = simulate({**base, "safety": {"filter": "none", "vehicle_faults": fault}})
    assert closest_to(unfiltered, 2) < 0.5  # contact with the frozen vehicle
    filtered = simulate({**base, "safety": {"filter": "barrier", "vehicle_faults": fault}})
    assert closest_to(filtered, 2) >= SEPARATION - TOLERANCE
    assert filtered.metrics["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
    assert filtered.metrics["min_obstacle_clearance_m"] >= CLEARANCE - TOLERANCE
    assert_held_still_where_braking_stopped_it(filtered, 2, 30.0)


@pytest.mark.parametrize("reported", [True, False], ids=["reported", "unreported"])
def test_a_vehicle_frozen_mid_crowd_is_avoided_with_the_separation(reported):
    """The swap with vehicle 0 frozen in a failsafe at t = 6 s, at 2.4-2.7 m/s among the others,
    saying so or not: it holds where braking stops it, so it does not fly back against the crowd,
    and the others keep the separation from it. When it held the point where the failsafe began, it
    overshot that point by up to 1.2 m and flew back to it, and the nearest other came to 0.640,
    0.712 and 0.717 m on these seeds (0.717, 0.648 and 0.646 m unreported)."""
    for seed in (1, 4, 7):
        fault = {"vehicle": 0, "kind": "failsafe_hold", "at_s": 6.0, "reported": reported}
        result = simulate(
            {**antipodal_swap_scenario(), "seed": seed, "safety": {"filter": "barrier", "vehicle_faults": [fault]}}
        )
        assert closest_to(result, 0) >= SEPARATION - TOLERANCE, (seed, closest_to(result, 0))
        assert_held_still_where_braking_stopped_it(result, 0, 6.0)


def test_a_vehicle_whose_filter_is_switched_off_is_avoided_with_the_separation():
    """The swap with vehicle 0's filter switched off from the start (it says so): it flies straight
    through the crowd, avoiding no one (k2d = 0). Without any filter the crowd piles up; with the
    others filtering, they keep the separation from it, taking all of the work of each pair with it."""
    fault = {"vehicle_faults": [{"vehicle": 0, "kind": "filter_off"}]}
    unfiltered = simulate({**antipodal_swap_scenario(), "seed": 1, "safety": {"filter": "none", **fault}})
    assert closest_to(unfiltered, 0) < 0.5
    for seed in (1, 2):
        filtered = simulate({**antipodal_swap_scenario(), "seed": seed, "safety": {"filter": "barrier", **fault}})
        assert closest_to(filtered, 0) >= SEPARATION - TOLERANCE
        assert filtered.metrics["min_inter_vehicle_distance_m"] >= SEPARATION - TOLERANCE


@pytest.mark.parametrize("seed", [9, 10])
def test_a_contact_flight_of_the_fault_matrix_keeps_the_poles(seed):
    """Fig. 11's triangle, tuned gains, 30 % of the neighbour messages lost and 200 ms of latency:
    with one slack shared by every row, seeds 9 and 10 touched a pole (clearance 0.204 m and
    0.167 m, 1 and 2 contacts), the relaxed solution trading the pole's row, known exactly, against
    rows of neighbours that loss and latency had made uncertain. The obstacle rows are now never
    relaxed while the box can meet them; these two flights fail on the filter before that change."""
    from conftest import SCENARIOS
    from pigeonlcm import Scenario

    data = Scenario.from_file(SCENARIOS / "ten-triangle-static.yaml").tuned().to_dict()
    data["network"] = {**data["network"], "loss": 0.3, "latency_ms": 200.0}
    data["safety"] = {"filter": "barrier"}
    metrics = simulate(data, seed=seed).metrics
    assert metrics["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
    assert metrics["min_obstacle_clearance_m"] >= 0.25 + 0.1  # body radius + 0.1 m
    assert metrics["safety_relaxed_count"] > 0  # the neighbour rows were relaxed, as the faults make them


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
def test_the_network_fault_matrix_flies_without_contact():
    """The four- and ten-vehicle scenarios (paper and tuned gains) with the filter over loss
    0/10/30/50 % x latency 0/50/100/200 ms, seeds 1-20 per cell: no contact, every clearance at
    least the body radius + 0.1 m, the separation kept (docs/fault-matrix.md)."""
    from pigeonlcm.experiments.fault_matrix import fault_cells, run_fault_matrix, summarise_cells

    cells = summarise_cells(run_fault_matrix(fault_cells(), range(1, 21), jobs=2))
    assert len(cells) == 48
    for cell in cells:
        assert cell["vehicle_vehicle_contacts"] == 0 and cell["vehicle_obstacle_contacts"] == 0, cell
        assert cell["min_clearance_m"] >= 0.25 + 0.1, cell
        assert cell["min_distance_m"] >= SEPARATION - TOLERANCE, cell
