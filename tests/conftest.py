"""Shared fixtures: the repository's paths and a small valid scenario to mutate."""

from __future__ import annotations

import copy
import pathlib

import pytest

TESTS = pathlib.Path(__file__).resolve().parent
REPOSITORY = TESTS.parent
SCENARIOS = REPOSITORY / "scenarios"


_SMALL_SCENARIO = {
    "name": "small",
    "duration_s": 4.0,
    "vehicles": {"count": 3},
    "formation": {
        "shape": "triangle",
        "spacing_m": 2.0,
        "center": {"start": [0.0, 0.0, 2.0], "velocity": [0.0, -1.0, 0.0], "start_time_s": 1.0},
    },
    "topology": "complete",
    "obstacles": [
        {"shape": "cylinder", "center": [0.0, -6.0], "radius": 0.3},
        {"quadrotor": True, "center": [4.0, -3.0, 2.0], "velocity": [-1.0, 0.0]},
    ],
}


@pytest.fixture
def small_scenario_dict():
    """A valid three-vehicle scenario as YAML would give it; each test gets its own copy."""
    return copy.deepcopy(_SMALL_SCENARIO)


@pytest.fixture
def scenarios_directory() -> pathlib.Path:
    return SCENARIOS
