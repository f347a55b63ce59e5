"""The paper's static experiments in the lockstep simulator, judged from ground truth: the two- and
four-vehicle scenarios end with no collision, separation >= 0.5 m and a final formation error under
0.2 m, over several seeds; the same scenarios turned by 45 and 90 degrees give the same metrics within
1e-9 m. The rotation runs switch sensor noise off: its realisations are drawn along the world's axes,
so a turned scenario would otherwise fly a different noise sample, not the same flight turned."""

import dataclasses
import math

import pytest

from conftest import SCENARIOS
from pigeonlcm import Scenario, simulate
from pigeonlcm.scenario.transforms import rotate_scenario

PAPER_STATIC_SCENARIOS = ["two-vehicle-static", "four-square-static"]
SEEDS = range(1, 9)
COMPARED_METRICS = ["min_inter_vehicle_distance_m", "min_obstacle_clearance_m", "final_formation_error_m"]


@pytest.fixture(scope="module")
def runs():
    """Each scenario flown once as written and once per rotation, shared by the tests below."""
    flown = {}
    for name in PAPER_STATIC_SCENARIOS:
        scenario = Scenario.from_file(SCENARIOS / f"{name}.yaml")
        for seed in SEEDS:
            flown[name, "seed", seed] = simulate(scenario, seed=seed)
        noiseless = dataclasses.replace(scenario, sensors={**scenario.sensors, "noise": False})
        for degrees in (0, 45, 90):
            flown[name, degrees] = simulate(rotate_scenario(noiseless, math.radians(degrees), about_xy=(5.0, 0.0)))
    return flown


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", PAPER_STATIC_SCENARIOS)
def test_paper_static_scenario_is_flown_safely_and_the_formation_recovers(runs, name, seed):
    result = runs[name, "seed", seed]
    metrics = result.metrics
    assert metrics["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
    assert metrics["min_inter_vehicle_distance_m"] >= 0.5
    assert metrics["final_formation_error_m"] < 0.2
    # The obstacles were actually avoided, not missed: the law acted on the way.
    assert result.detected_obstacles.max() > 0
    assert metrics["success"] is True


@pytest.mark.parametrize("degrees", [45, 90])
@pytest.mark.parametrize("name", PAPER_STATIC_SCENARIOS)
def test_rotated_scenario_gives_the_same_metrics(runs, name, degrees):
    straight, turned = runs[name, 0].metrics, runs[name, degrees].metrics
    for key in COMPARED_METRICS:
        # Measured: the turned runs differ from the straight one by at most 1.3e-14 m (rounding of
        # the rotated coordinates, 30-135 deg, both scenarios): 1e-9 m leaves room for a compiler's
        # reordering of floating-point operations but not for any steering that depends on the axes.
        assert turned[key] == pytest.approx(straight[key], abs=1e-9), key
    assert turned["collisions"] == straight["collisions"]


@pytest.mark.slow
@pytest.mark.parametrize("name", PAPER_STATIC_SCENARIOS)
def test_forty_seeds_of_the_paper_static_scenario_all_succeed(name):
    # The README's "40 seeds each, 40/40" and docs/control-law.md's smallest clearance over 40 seeds
    # of the two-vehicle scenario: seeds 1-40 with the paper's gains, every one a success.
    scenario = Scenario.from_file(SCENARIOS / f"{name}.yaml")
    results = {seed: simulate(scenario, seed=seed).metrics for seed in range(1, 41)}
    succeeded = [seed for seed, metrics in results.items() if metrics["success"] is True]
    smallest_clearance = min(metrics["min_obstacle_clearance_m"] for metrics in results.values())
    print(f"{name}: {len(succeeded)}/40 succeed, smallest obstacle clearance {smallest_clearance:.2f} m")
    assert len(succeeded) == 40, sorted(set(results) - set(succeeded))
