"""Geometric transforms of whole scenarios, e.g. to check that the law does not depend on the
direction of flight: the same encounter flown along another heading."""

from __future__ import annotations

import dataclasses
import math
from typing import Optional, Sequence

import numpy as np

from pigeonlcm.scenario.model import Scenario
from pigeonlcm.scenario.schema import ScenarioError


def _rotation(angle_rad: float) -> np.ndarray:
    cosine, sine = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[cosine, -sine, 0.0], [sine, cosine, 0.0], [0.0, 0.0, 1.0]])


def rotate_scenario(
    scenario: Scenario, angle_rad: float, about_xy: Sequence[float] = (0.0, 0.0), seed: Optional[int] = None
) -> Scenario:
    """The scenario turned by angle_rad about the vertical through about_xy: formation offsets,
    centre and its velocity, starting positions (the seeded spread is resolved first, with seed or
    the scenario's), yaws, obstacles with their motion, and the steady wind. Boxes are axis-aligned
    and so cannot be turned: a scenario with a box raises ScenarioError."""
    turn = _rotation(angle_rad)
    pivot = np.array([about_xy[0], about_xy[1], 0.0])

    def point(value) -> tuple:
        return tuple(float(x) for x in turn @ (np.asarray(value, float) - pivot) + pivot)

    def vector(value) -> tuple:
        return tuple(float(x) for x in turn @ np.asarray(value, float))

    obstacles = []
    for index, obstacle in enumerate(scenario.obstacles):
        if obstacle.shape == "box":
            raise ScenarioError(
                f"obstacles[{index}].shape", "box", "a cylinder or sphere", "axis-aligned boxes cannot be rotated"
            )
        centre = point(obstacle.center)
        obstacles.append(
            dataclasses.replace(
                obstacle,
                center=centre,
                velocity=None if obstacle.velocity is None else vector(tuple(obstacle.velocity)[:2] + (0.0,))[:2],
                waypoints=None if obstacle.waypoints is None else [point(w) for w in obstacle.waypoints],
            )
        )
    formation = dataclasses.replace(
        scenario.formation,
        offsets=[vector(offset) for offset in scenario.formation.offsets],
        center_start=point(scenario.formation.center_start),
        center_velocity=vector(scenario.formation.center_velocity),
        shape=None,
        size_m=None,
    )
    yaws = scenario.initial_yaws_rad or [0.0] * scenario.vehicle_count
    wind = dict(scenario.wind)
    if "steady" in wind:
        wind["steady"] = vector(wind["steady"])
    return dataclasses.replace(
        scenario,
        formation=formation,
        initial_positions=[point(p) for p in scenario.starting_positions(seed)],
        initial_yaws_rad=[float(yaw + angle_rad) for yaw in yaws],
        obstacles=obstacles,
        wind=wind,
    )
