"""Formation shapes of a scenario as per-vehicle offsets about the formation centre (m, z = 0).

Vehicle indices are counted from 0 here; the paper counts from 1, so the paper's vehicle i is our
vehicle i - 1. The conventions (see docs/scenarios.md):

- polygon: regular N-gon of circumradius r, our vehicle k at angle -2*pi*(k+1)/N from +x, which is the
  paper's four-vehicle formula pc_i = (beta + alpha cos(2 pi (-i)/4), alpha sin(2 pi (-i)/4)).
- circle: radius r, vehicle k at angle 2*pi*k/N, the paper's rotating circle at t = 0 (its rotation
  comes from the formation's rotation rate).
- line: N vehicles `spacing` apart on the horizontal perpendicular to the centre's velocity.
- triangle: a triangular lattice of side `spacing`, rows of 1, 2, 3, ... vehicles, the apex pointing
  along the centre's velocity, centred on its centroid.

"Along the centre's velocity" uses its horizontal direction; with no horizontal velocity it is +x.
"""

from __future__ import annotations

import math
from typing import List, Sequence

import numpy as np

SHAPES = ("polygon", "triangle", "line", "circle")
# Which size parameter each shape takes.
SHAPE_SIZE_FIELD = {"polygon": "radius_m", "circle": "radius_m", "line": "spacing_m", "triangle": "spacing_m"}


def heading_axes(centre_velocity: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """Unit forward (horizontal direction of the velocity, +x when it has none) and left axes."""
    horizontal = np.array([float(centre_velocity[0]), float(centre_velocity[1]), 0.0])
    norm = float(np.linalg.norm(horizontal))
    forward = horizontal / norm if norm > 1e-12 else np.array([1.0, 0.0, 0.0])
    left = np.array([-forward[1], forward[0], 0.0])
    return forward, left


def polygon_offsets(vehicle_count: int, radius: float) -> np.ndarray:
    paper_index = np.arange(1, vehicle_count + 1)
    angles = 2.0 * math.pi * (-paper_index) / vehicle_count
    return np.column_stack([radius * np.cos(angles), radius * np.sin(angles), np.zeros(vehicle_count)])


def circle_offsets(vehicle_count: int, radius: float) -> np.ndarray:
    angles = 2.0 * math.pi * np.arange(vehicle_count) / vehicle_count
    return np.column_stack([radius * np.cos(angles), radius * np.sin(angles), np.zeros(vehicle_count)])


def line_offsets(vehicle_count: int, spacing: float, centre_velocity: Sequence[float]) -> np.ndarray:
    _, left = heading_axes(centre_velocity)
    lateral = (np.arange(vehicle_count) - (vehicle_count - 1) / 2.0) * spacing
    return lateral[:, None] * left[None, :]


def triangle_offsets(vehicle_count: int, spacing: float, centre_velocity: Sequence[float]) -> np.ndarray:
    forward, left = heading_axes(centre_velocity)
    row_depth = spacing * math.sqrt(3.0) / 2.0
    along: List[float] = []
    across: List[float] = []
    row = 0
    while len(along) < vehicle_count:
        in_row = min(row + 1, vehicle_count - len(along))
        for slot in range(in_row):
            along.append(-row * row_depth)
            across.append((slot - (in_row - 1) / 2.0) * spacing)
        row += 1
    along_array = np.array(along) - np.mean(along)
    across_array = np.array(across) - np.mean(across)
    return along_array[:, None] * forward[None, :] + across_array[:, None] * left[None, :]


def shape_offsets(shape: str, vehicle_count: int, size: float, centre_velocity: Sequence[float]) -> np.ndarray:
    """Offsets (vehicle_count x 3) of a named shape; size is radius_m or spacing_m per SHAPE_SIZE_FIELD."""
    if shape == "polygon":
        return polygon_offsets(vehicle_count, size)
    if shape == "circle":
        return circle_offsets(vehicle_count, size)
    if shape == "line":
        return line_offsets(vehicle_count, size, centre_velocity)
    if shape == "triangle":
        return triangle_offsets(vehicle_count, size, centre_velocity)
    raise ValueError(f"formation.shape: {shape!r}: expected one of {', '.join(SHAPES)}")
