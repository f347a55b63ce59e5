"""The antipodal swap: vehicles on a circle, each flown to the point across it, all through the
centre at once, with the law's repulsion off (k2d = 0): only a safety filter keeps them apart."""

from __future__ import annotations

import math

SWAP_COUNT = 16
SWAP_RADIUS = 6.0  # m: 2.4 m apart on the circle


def swap_starts(count: int = SWAP_COUNT, radius: float = SWAP_RADIUS) -> list:
    return [
        [radius * math.cos(2 * math.pi * k / count), radius * math.sin(2 * math.pi * k / count), 2.0]
        for k in range(count)
    ]


def antipodal_swap_scenario(count: int = SWAP_COUNT, radius: float = SWAP_RADIUS, duration_s: float = 25.0) -> dict:
    starts = swap_starts(count, radius)
    return {
        "name": f"antipodal-swap-{count}",
        "duration_s": duration_s,
        "vehicles": {"count": count, "initial_positions": starts},
        "formation": {"offsets": [[-x, -y, 0.0] for x, y, _ in starts], "center": {"start": [0.0, 0.0, 2.0]}},
        "gains": {"k2d": 0.0},
    }
