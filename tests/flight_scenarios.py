"""Scenarios the lockstep flight tests share: four vehicles in a square (radius 2.5 m, neighbours
3.5 m apart along the edges) flying along -Y from t = 2 s on the complete graph."""

from __future__ import annotations

from pigeonlcm import Scenario


def four_vehicle_square_along_minus_y(name: str, seed: int, speed: float, **fields) -> Scenario:
    """The square, with any further top-level scenario fields (obstacles, wind, network, ...)."""
    return Scenario.from_dict(
        {
            "name": name,
            "duration_s": 30.0,
            "seed": seed,
            "vehicles": {"count": 4},
            "formation": {
                "shape": "polygon",
                "radius_m": 2.5,
                "center": {"start": [0.0, 0.0, 2.0], "velocity": [0.0, -speed, 0.0], "start_time_s": 2.0},
            },
            "topology": "complete",
            **fields,
        }
    )
