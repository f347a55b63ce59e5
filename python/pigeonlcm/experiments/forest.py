"""Random forests: seeded scenarios of a formation (hexagon, triangle, line or square of 4-12
vehicles, any heading) crossing a strip of poles and boxes placed at a minimum spacing, with sensor
noise and wind on, and the benchmark that flies many of them with and without the safety filter
(collisions, smallest distances, the time to cross, the filter's correction). docs/forest.md."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from pigeonlcm.experiments.tasks import run_tasks

# name: (formation shape, its size field, size in m, vehicle counts to draw from)
FOREST_FORMATIONS: Dict[str, Tuple[str, str, float, Tuple[int, ...]]] = {
    "hexagon": ("polygon", "radius_m", 3.0, (6,)),
    "triangle": ("triangle", "spacing_m", 2.0, (6, 10)),
    "line": ("line", "spacing_m", 2.0, (4, 5, 6)),
    "square": ("polygon", "radius_m", 2.5, (4,)),
    "circle": ("circle", "radius_m", 3.5, (8, 12)),
}
FOREST_HEADINGS_DEG = (0.0, 45.0, 90.0, 135.0, 200.0, 270.0, 315.0)
# The paper's gains that the random sets scale, each by a factor in [0.5, 1.5].
SCALED_GAINS = ("k1c", "k2c", "k1o", "k2o", "k_x_v", "k_y_v", "k2d")
PAPER_GAINS = {"k1c": 40.0, "k2c": 2.0, "k1o": 10.0, "k2o": 0.5, "k_x_v": 0.15, "k_y_v": -0.1, "k2d": 2.0}

FOREST_START_M = 6.0  # along the heading, from the formation's start to the first row
FOREST_LENGTH_M = 18.0
FOREST_HALF_WIDTH_M = 9.0
FOREST_SPEED_MPS = 1.0
ALTITUDE_M = 2.0


@dataclass
class ForestSpec:
    seed: int
    formation: str = "hexagon"
    vehicle_count: int = 6
    heading_deg: float = 45.0
    poles: int = 8
    boxes: int = 2
    spacing_m: float = 5.0  # centre to centre between any two obstacles, at least
    gains: Dict[str, float] = field(default_factory=dict)  # over the paper's
    safety: str = "none"

    @property
    def label(self) -> str:
        gains = "paper" if not self.gains else "random"
        return f"forest-{self.formation}{self.vehicle_count}-h{self.heading_deg:g}-s{self.seed}-{gains}"


def place_obstacles(spec: ForestSpec) -> List[Dict[str, Any]]:
    """Poles (radius 0.3-0.6 m) and boxes (half sides 0.3-0.6 m) at uniform random points of the
    strip, each at least spacing_m from every other (rejection sampling, seeded)."""
    generator = np.random.default_rng(spec.seed)
    heading = math.radians(spec.heading_deg)
    along = np.array([math.cos(heading), math.sin(heading)])
    across = np.array([-along[1], along[0]])
    kinds = ["cylinder"] * spec.poles + ["box"] * spec.boxes
    points: List[np.ndarray] = []
    obstacles: List[Dict[str, Any]] = []
    for kind in kinds:
        for _ in range(2000):
            offset = generator.uniform(FOREST_START_M, FOREST_START_M + FOREST_LENGTH_M) * along
            offset = offset + generator.uniform(-FOREST_HALF_WIDTH_M, FOREST_HALF_WIDTH_M) * across
            if all(np.linalg.norm(offset - point) >= spec.spacing_m for point in points):
                break
        else:
            continue  # the strip is full at this spacing: fewer obstacles
        points.append(offset)
        size = float(generator.uniform(0.3, 0.6))
        centre = [float(offset[0]), float(offset[1]), ALTITUDE_M]
        if kind == "cylinder":
            obstacles.append({"shape": "cylinder", "center": centre, "radius": size})
        else:
            other = float(generator.uniform(0.3, 0.6))
            obstacles.append({"shape": "box", "center": centre, "half_extents": [size, other, 5.0]})
    return obstacles


def forest_scenario(spec: ForestSpec) -> Dict[str, Any]:
    """The scenario mapping (as in YAML) of one forest flight."""
    shape, size_field, size, _ = FOREST_FORMATIONS[spec.formation]
    heading = math.radians(spec.heading_deg)
    velocity = [FOREST_SPEED_MPS * math.cos(heading), FOREST_SPEED_MPS * math.sin(heading), 0.0]
    travel = FOREST_START_M + FOREST_LENGTH_M + 8.0
    return {
        "name": spec.label,
        "description": "A formation crosses a random forest of poles and boxes (docs/forest.md).",
        "duration_s": 3.0 + travel / FOREST_SPEED_MPS + 8.0,
        "seed": spec.seed,
        "vehicles": {"count": spec.vehicle_count},
        "formation": {
            "shape": shape,
            size_field: size,
            "center": {"start": [0.0, 0.0, ALTITUDE_M], "velocity": velocity, "start_time_s": 3.0},
        },
        "topology": "complete",
        "obstacles": place_obstacles(spec),
        "gains": dict(spec.gains),
        "wind": {"steady": [0.3, -0.2, 0.0], "gust_stddev": 0.3},
        "safety": {"filter": spec.safety},
    }


def forest_specs(count: int, first_seed: int = 1, random_gain_share: float = 0.5) -> List[ForestSpec]:
    """count forests cycling through the formations and headings; about random_gain_share of them
    with the paper's gains each scaled by a seeded factor in [0.5, 1.5], the rest with the paper's."""
    names = list(FOREST_FORMATIONS)
    specs = []
    for index in range(count):
        seed = first_seed + index
        generator = np.random.default_rng(10_000 + seed)
        formation = names[index % len(names)]
        counts = FOREST_FORMATIONS[formation][3]
        heading = FOREST_HEADINGS_DEG[(index // len(names)) % len(FOREST_HEADINGS_DEG)]
        gains: Dict[str, float] = {}
        if generator.uniform() < random_gain_share:
            gains = {name: PAPER_GAINS[name] * float(generator.uniform(0.5, 1.5)) for name in SCALED_GAINS}
        specs.append(
            ForestSpec(
                seed=seed,
                formation=formation,
                vehicle_count=int(counts[index % len(counts)]),
                heading_deg=heading,
                gains=gains,
            )
        )
    return specs


def crossing_time(times: np.ndarray, positions: np.ndarray, heading_deg: float) -> Optional[float]:
    """Seconds from the formation's start until every vehicle is past the forest's far edge along
    the heading (None when one never is)."""
    heading = math.radians(heading_deg)
    along = positions[:, :, 0] * math.cos(heading) + positions[:, :, 1] * math.sin(heading)
    past = np.all(along >= FOREST_START_M + FOREST_LENGTH_M, axis=1)
    if not past.any():
        return None
    return float(times[int(np.argmax(past))]) - 3.0


def fly_forest(task: Tuple[Dict[str, Any], int, float]) -> Tuple[Dict[str, Any], None]:
    """One forest flight: the metrics that the benchmark summarises. Top level for worker processes."""
    from pigeonlcm.sim.lockstep import simulate

    data, seed, heading = task
    result = simulate(data, seed=seed)
    metrics = result.metrics
    return {
        "name": data["name"],
        "safety": data["safety"]["filter"],
        "vehicle_vehicle": metrics["collisions"]["vehicle_vehicle"],
        "vehicle_obstacle": metrics["collisions"]["vehicle_obstacle"],
        "min_distance_m": metrics["min_inter_vehicle_distance_m"],
        "min_clearance_m": metrics["min_obstacle_clearance_m"],
        "crossing_time_s": crossing_time(result.times, result.positions, heading),
        "safety_active_share": metrics.get("safety_active_share", 0.0),
        "safety_relaxed_count": metrics.get("safety_relaxed_count", 0),
        "mean_safety_correction_mps2": metrics.get("mean_safety_correction_mps2", 0.0),
        "real_time_factor": result.real_time_factor,
    }, None


def run_forests(
    specs: Sequence[ForestSpec],
    filters: Sequence[str] = ("none", "barrier"),
    jobs: int = 1,
    on_done: Optional[Callable[[int, Dict[str, Any]], None]] = None,
) -> List[Dict[str, Any]]:
    """Flies every forest once per filter; the per-flight rows in the order (spec, filter)."""
    tasks = []
    for spec in specs:
        for name in filters:
            spec_with_filter = ForestSpec(**{**spec.__dict__, "safety": name})
            tasks.append((forest_scenario(spec_with_filter), spec.seed, spec.heading_deg))
    return [row for row, _ in run_tasks(tasks, jobs=jobs, on_done=on_done, function=fly_forest)]


def summarise_forests(rows: Sequence[Dict[str, Any]]) -> Dict[str, Dict[str, Any]]:
    """Per filter: flights, collisions of each kind, the smallest distances, the mean crossing time
    over the flights that crossed with every filter, and the filter's mean activity."""
    by_filter: Dict[str, List[Dict[str, Any]]] = {}
    for row in rows:
        by_filter.setdefault(row["safety"], []).append(row)
    crossed_by_all = None
    for flights in by_filter.values():
        crossed = {row["name"] for row in flights if row["crossing_time_s"] is not None}
        crossed_by_all = crossed if crossed_by_all is None else crossed_by_all & crossed
    summary: Dict[str, Dict[str, Any]] = {}
    for name, flights in by_filter.items():
        crossing = [row["crossing_time_s"] for row in flights if row["name"] in (crossed_by_all or set())]
        distances = [row["min_distance_m"] for row in flights if row["min_distance_m"] is not None]
        clearances = [row["min_clearance_m"] for row in flights if row["min_clearance_m"] is not None]
        summary[name] = {
            "flights": len(flights),
            "flights_with_collision": sum(1 for row in flights if row["vehicle_vehicle"] or row["vehicle_obstacle"]),
            "vehicle_vehicle_collisions": sum(row["vehicle_vehicle"] for row in flights),
            "vehicle_obstacle_collisions": sum(row["vehicle_obstacle"] for row in flights),
            "min_distance_m": min(distances) if distances else None,
            "min_clearance_m": min(clearances) if clearances else None,
            "not_crossed": sum(1 for row in flights if row["crossing_time_s"] is None),
            "mean_crossing_time_s": float(np.mean(crossing)) if crossing else None,
            "safety_active_share": float(np.mean([row["safety_active_share"] for row in flights])),
            "safety_relaxed_count": sum(row["safety_relaxed_count"] for row in flights),
            "mean_safety_correction_mps2": float(np.mean([row["mean_safety_correction_mps2"] for row in flights])),
            "mean_real_time_factor": float(np.mean([row["real_time_factor"] for row in flights])),
        }
    return summary
