"""Flights through the real processes (`pigeon-swarm launch`) that pass only if the vehicles avoid:
two vehicles in a line past two parked quadrotors (scenarios/two-vehicle-static.yaml), which hit
one without the obstacle steering (k3d = 0), and a triangle crossed by a moving quadrotor
(scenarios/three-triangle-moving-obstacle.yaml), whose vehicles come within R_c of each other while
they dodge it and touch without the repulsion (5) (k2d = 0). Each is flown with the law and, as its
negative control, without that term, which must collide. Every assertion is on the plant's ground
truth (the launch's trajectories.npz), none on the law's telemetry. The scenarios are shortened
(the formation starts closer to the obstacle and sooner) so that each flight takes ~20 s; their
figures in the lockstep simulator are in the comments beside the assertions."""

from __future__ import annotations

import numpy as np
import yaml

from conftest import REPOSITORY
from launcher_run import REALTIME, LauncherRun, summary_of
from pigeonlcm.analysis.metrics import DEFAULT_VEHICLE_RADIUS, minimum_pair_distances
from runtime_availability import needs_runtime

TWO_VEHICLE = REPOSITORY / "scenarios" / "two-vehicle-static.yaml"
CROSSING = REPOSITORY / "scenarios" / "three-triangle-moving-obstacle.yaml"
CONTACT_DISTANCE = 2.0 * DEFAULT_VEHICLE_RADIUS  # two centres closer than this: a collision (metrics.py)
COLLISION_TRIGGER_DISTANCE = 1.8  # R_c, the law's default (law_parameters.hpp)


def two_vehicles_past_parked_quadrotors(**gains) -> dict:
    """two-vehicle-static with the line starting 4 m before the obstacles instead of 8 m and moving
    from t = 3 s instead of 10 s: it reaches them at t = 11 s and is past them at the end, 15 s."""
    scenario = yaml.safe_load(TWO_VEHICLE.read_text())
    scenario["formation"]["center"].update(start=[5.0, 4.0, 2.0], start_time_s=3)
    scenario["duration_s"] = 15
    scenario["gains"].update(gains)
    return scenario


def triangle_crossed_by_a_quadrotor(**gains) -> dict:
    """three-triangle-moving-obstacle with the same crossing 11 s sooner (the triangle and the
    obstacle start 4 m further along and move from t = 3 s), flown 13 s (closest at 10-12 s), the
    triangle 2.2 m a side instead of 2.5 m, k_x_v = 0.5 instead of the paper's 0.65 (whose avoidance
    of the obstacle itself fails in some seeds, docs/results.md) and k2d = 12 instead of 2. Chosen
    from lockstep seeds 1-40 so that each outcome is far from its bound: without the repulsion the
    dodge throws two vehicles to 0.27-0.39 m between centres (contact: 0.5 m); with it they keep
    0.67-1.01 m apart, inside R_c, and 0.58-0.86 m off the obstacle. The braking reading of (9)
    (along_track_sense: brake): under the default push reading the dodge no longer throws two
    vehicles together (2.24 m apart without the repulsion), so only this encounter needs R_c."""
    scenario = yaml.safe_load(CROSSING.read_text())
    scenario["formation"]["center"].update(start=[0.0, 5.5, 2.0], start_time_s=3)
    scenario["formation"]["spacing_m"] = 2.2
    scenario["obstacles"][0].update(center=[6.0, -2.0, 2.0], start_time_s=3)
    scenario["duration_s"] = 13
    scenario["gains"].update(k_x_v=0.5, k2d=12.0, along_track_sense="brake")
    scenario["gains"].update(gains)
    scenario.pop("gains_tuned", None)
    return scenario


def fly(namespace, directory, scenario: dict, law_intact: bool) -> dict:
    """Launches scenario (a dict as in YAML) in namespace, checks that every vehicle flew it to its
    end (and, with the law intact, that the launch ended with status 0) and returns the ground
    truth of its trajectories.npz."""
    directory.mkdir()
    path = directory / "scenario-flown.yaml"
    path.write_text(yaml.safe_dump(scenario, sort_keys=False))
    out = directory / "out"
    run = LauncherRun(namespace, ["--scenario", str(path), "--no-plots", *REALTIME, "--out", str(out)])
    code = run.finish(timeout=120)
    summary = summary_of(out)
    assert summary["completed"] and summary["flown_seconds"] >= scenario["duration_s"] - 0.1, run.stderr
    assert summary["failed_vehicles"] == [], run.stderr
    if law_intact:
        assert code == 0, run.stderr
    return dict(np.load(out / "trajectories.npz"))


@needs_runtime
def test_two_vehicles_steer_round_the_parked_quadrotors(namespace, tmp_path):
    scenario = two_vehicles_past_parked_quadrotors()
    truth = fly(namespace, tmp_path / "with-steering", scenario, law_intact=True)
    # Lockstep: 0.46-0.48 m from an obstacle's surface at the closest (seeds 1-3); contact is 0.25 m.
    assert truth["obstacle_clearances"].min() >= DEFAULT_VEHICLE_RADIUS + 0.1
    # And they went past them (the obstacles are at y = 0): no clearance kept by stopping short.
    assert (truth["positions"][-1, :, 1] < -1.0).all(), truth["positions"][-1]


@needs_runtime
def test_two_vehicles_without_the_obstacle_steering_hit_a_parked_quadrotor(namespace, tmp_path):
    scenario = two_vehicles_past_parked_quadrotors(k3d=0.0)
    truth = fly(namespace, tmp_path / "blind", scenario, law_intact=False)
    # Lockstep: -0.23 m (a centre inside the obstacle's body).
    assert truth["obstacle_clearances"].min() < DEFAULT_VEHICLE_RADIUS


@needs_runtime
def test_a_triangle_dodging_a_crossing_quadrotor_keeps_its_vehicles_apart(namespace, tmp_path):
    scenario = triangle_crossed_by_a_quadrotor()
    truth = fly(namespace, tmp_path / "with-repulsion", scenario, law_intact=True)
    closest = minimum_pair_distances(truth["positions"]).min()
    # Lockstep: 0.67-1.01 m (seeds 1-40): inside R_c, so the repulsion acted, and no contact.
    assert CONTACT_DISTANCE + 0.1 <= closest < COLLISION_TRIGGER_DISTANCE
    assert truth["obstacle_clearances"].min() >= DEFAULT_VEHICLE_RADIUS + 0.1  # lockstep 0.58-0.86 m


@needs_runtime
def test_a_triangle_dodging_a_crossing_quadrotor_without_the_repulsion_collides(namespace, tmp_path):
    scenario = triangle_crossed_by_a_quadrotor(k2d=0.0)
    truth = fly(namespace, tmp_path / "blind", scenario, law_intact=False)
    # Lockstep: 0.27-0.39 m between two centres (seeds 1-40).
    assert minimum_pair_distances(truth["positions"]).min() < CONTACT_DISTANCE
