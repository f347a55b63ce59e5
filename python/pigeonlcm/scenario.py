"""Scenarios: the YAML description of one lockstep experiment (vehicles, formation, topology,
obstacles, gains, vehicle, sensors, wind, network), parsed into plain dataclasses with every field
checked. The format is documented in docs/scenarios.md; the conversion to the C++ core's
SimulationConfig lives in simulation.py."""

from __future__ import annotations

import dataclasses
import math
import os
import re
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np
import yaml

from pigeonlcm.formation_shapes import SHAPE_SIZE_FIELD, SHAPES, shape_offsets
from pigeonlcm.scenario_schema import (
    MISSING,
    MappingReader,
    ScenarioError,
    boolean,
    choice,
    integer,
    list_of,
    matrix_rows,
    number,
    text,
    vector,
)

__all__ = ["Scenario", "ScenarioError", "FormationSpec", "ObstacleSpec", "NetworkSpec", "ControllerSpec",
           "LAW_PARAMETER_NAMES", "VEHICLE_PARAMETER_NAMES", "SENSOR_FIELDS", "WIND_FIELDS", "CONTROLLER_KINDS"]

Vector3 = Tuple[float, ...]  # three components once parsed

DEFAULT_PHYSICS_RATE_HZ = 1000
DEFAULT_RECORD_RATE_HZ = 50
DEFAULT_SEED = 1
QUADROTOR_OBSTACLE_RADIUS = 0.25  # m, a parked or scripted quadrotor's body with propellers
SPREAD_RADIUS = 1.0               # m, the largest horizontal offset of a seeded start from its slot
SPREAD_MINIMUM_SEPARATION = 1.0   # m, seeded starts are redrawn until no two are closer than this
SPREAD_ATTEMPTS = 200

# The law's parameters by their paper names (cpp/control/include/pigeon/law_parameters.hpp).
# The checks here only catch what no reading of the paper allows; the core validates the rest.
_finite = number()
LAW_PARAMETER_PARSERS = {
    "k1p": _finite, "k1v": _finite, "k2p": _finite, "k2v": _finite,
    "R_c": number("m", strictly_positive=True), "k1c": _finite, "k2c": _finite,
    "R_p": number("m", strictly_positive=True), "theta_p": number("rad", minimum=0.0, maximum=math.pi,
                                                                   inclusive_minimum=False),
    "k1o": _finite, "k2o": _finite, "k_x_v": _finite, "k_y_v": _finite,
    "R_o": number("m", strictly_positive=True),
    "k1d": _finite, "k2d": _finite, "k3d": _finite,
    "v_max": number("m/s", strictly_positive=True), "a_max": number("m/s^2", strictly_positive=True),
    "flight_direction_min_speed": number("m/s", minimum=0.0),
}
LAW_PARAMETER_NAMES = tuple(LAW_PARAMETER_PARSERS)
# K1 = I3 (x) [k1p, k1v], K2 = I3 (x) [k2p, k2v], as the paper writes them.
GAIN_MATRIX_ALIASES = {"K1": ("k1p", "k1v"), "K2": ("k2p", "k2v")}

_positive = number(strictly_positive=True)
_positive_vector = vector((3,), element=_positive)
VEHICLE_PARAMETER_PARSERS = {
    "mass": number("kg", strictly_positive=True),
    "wheelbase": number("m", strictly_positive=True),
    "inertia": vector((3,), "kg m^2", element=_positive),
    "thrust_coefficient": number("N/(rad/s)^2", strictly_positive=True),
    "drag_torque_coefficient": number("N m/(rad/s)^2", strictly_positive=True),
    "motor_time_constant": number("s", strictly_positive=True),
    "min_motor_speed": number("rad/s", minimum=0.0),
    "max_motor_speed": number("rad/s", strictly_positive=True),
    "linear_drag": vector((3,), "N/(m/s)", element=number(minimum=0.0)),
    "body_radius": number("m", strictly_positive=True),
}
VEHICLE_PARAMETER_NAMES = tuple(VEHICLE_PARAMETER_PARSERS)

_non_negative = number(minimum=0.0)
SENSOR_FIELDS = {
    "noise": boolean(),
    "position_stddev": number("m", minimum=0.0),
    "velocity_stddev": number("m/s", minimum=0.0),
    "attitude_stddev": number("rad", minimum=0.0),
    "rate_stddev": number("rad/s", minimum=0.0),
    "rate_bias_random_walk": number("rad/s/sqrt(s)", minimum=0.0),
}
WIND_FIELDS = {
    "steady": vector((2, 3), "m/s"),
    "gust_stddev": number("m/s", minimum=0.0),
    "gust_time_constant": number("s", strictly_positive=True),
}
_probability = number(minimum=0.0, maximum=1.0)
NETWORK_FIELDS = ("latency_ms", "jitter_ms", "loss", "burst_enter_probability", "burst_exit_probability",
                  "burst_loss_probability", "range_m", "neighbour_timeout_s")
OBSTACLE_FIELDS = ("shape", "center", "radius", "height", "half_extents", "velocity", "waypoints", "speed",
                   "loop", "start_time_s", "quadrotor")
OBSTACLE_SHAPES = ("cylinder", "sphere", "box")
TOPOLOGIES = ("complete", "ring")
TOP_LEVEL_FIELDS = ("name", "description", "duration_s", "physics_rate_hz", "record_rate_hz", "seed",
                    "vehicles", "formation", "topology", "obstacles", "gains", "gains_tuned", "controller", "vehicle",
                    "sensors", "wind", "network")

# The controller in each vehicle's 20 Hz slot: the paper's law (its parameters are `gains`) or a
# baseline with its own parameters (cpp/control/include/pigeon/artificial_potential_field.hpp and
# model_predictive_controller.hpp; docs/experiments.md).
CONTROLLER_KINDS = ("paper", "apf", "mpc")
_non_negative_gain = number(minimum=0.0)
CONTROLLER_PARAMETER_PARSERS: Dict[str, Dict[str, Any]] = {
    "paper": {},
    "apf": {
        "attractive_gain": number("1/s^2", strictly_positive=True),
        "conic_distance": number("m", strictly_positive=True),
        "damping_gain": _non_negative_gain,
        "obstacle_gain": _non_negative_gain,
        "obstacle_influence": number("m", strictly_positive=True),
        "rotational_ratio": _non_negative_gain,
        "neighbour_gain": _non_negative_gain,
        "neighbour_influence": number("m", strictly_positive=True),
        "vehicle_radius": number("m", minimum=0.0),
        "v_max": number("m/s", strictly_positive=True),
        "a_max": number("m/s^2", strictly_positive=True),
    },
    "mpc": {
        "horizon_steps": integer(minimum=2, maximum=200),
        "prediction_step": number("s", strictly_positive=True),
        "position_weight": _non_negative_gain,
        "velocity_weight": _non_negative_gain,
        "acceleration_weight": number(strictly_positive=True),
        "acceleration_rate_weight": _non_negative_gain,
        "obstacle_weight": _non_negative_gain,
        "obstacle_margin": number("m", minimum=0.0),
        "vehicle_radius": number("m", minimum=0.0),
        "neighbour_weight": _non_negative_gain,
        "neighbour_safe_distance": number("m", minimum=0.0),
        "sensing_range": number("m", strictly_positive=True),
        "limit_weight": _non_negative_gain,
        "v_max": number("m/s", strictly_positive=True),
        "a_max": number("m/s^2", strictly_positive=True),
        "iterations": integer(minimum=1, maximum=50),
        "obstacle_report_distance": number("m", minimum=0.0),
        "neighbour_report_distance": number("m", minimum=0.0),
    },
}
_NAME_PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")


@dataclass
class FormationSpec:
    """c_i(t): offsets about a centre that holds at center_start until center_start_time_s, then
    moves at center_velocity; the offsets rotate about +z at rotation_rate_rad_s."""

    offsets: List[Vector3]
    center_start: Vector3
    center_velocity: Vector3 = (0.0, 0.0, 0.0)
    center_start_time_s: float = 0.0
    rotation_rate_rad_s: float = 0.0
    shape: Optional[str] = None    # when the offsets come from a named shape
    size_m: Optional[float] = None  # its radius_m or spacing_m

    def slot_positions(self) -> np.ndarray:
        """Desired positions at t = 0 (N x 3)."""
        return np.asarray(self.center_start)[None, :] + np.asarray(self.offsets, dtype=float)


@dataclass
class ObstacleSpec:
    shape: str
    center: Vector3                      # m, at time 0 (the first waypoint when there are waypoints)
    radius: Optional[float] = None       # m (cylinder, sphere)
    height: Optional[float] = None       # m (cylinder; the core's default when None)
    half_extents: Optional[Vector3] = None  # m (box)
    velocity: Optional[Vector3] = None   # m/s, constant-velocity motion
    waypoints: Optional[List[Vector3]] = None
    speed: Optional[float] = None        # m/s along the waypoints
    loop: bool = False
    start_time_s: float = 0.0
    quadrotor: bool = False

    @property
    def motion(self) -> str:
        if self.waypoints is not None:
            return "waypoints"
        if self.velocity is not None:
            return "constant_velocity"
        return "static"

    def footprint_radius(self) -> float:
        """Radius of the horizontal footprint (circumscribed for boxes), m."""
        if self.shape == "box":
            assert self.half_extents is not None
            return math.hypot(self.half_extents[0], self.half_extents[1])
        assert self.radius is not None
        return self.radius


@dataclass
class NetworkSpec:
    latency_ms: float = 0.0
    jitter_ms: float = 0.0
    loss: float = 0.0
    burst_enter_probability: float = 0.0
    burst_exit_probability: float = 1.0
    burst_loss_probability: float = 1.0
    range_m: Optional[float] = None  # None: unlimited
    neighbour_timeout_s: Optional[float] = None  # None: the core's default (0.5 s)


@dataclass
class ControllerSpec:
    """kind: paper (the law, tuned by `gains`), apf or mpc; parameters: the baseline's overrides."""

    kind: str = "paper"
    parameters: Dict[str, float] = field(default_factory=dict)


@dataclass
class Scenario:
    name: str
    duration_s: float
    vehicle_count: int
    formation: FormationSpec
    topology: Union[str, List[Tuple[int, int]]] = "complete"
    initial_positions: Optional[List[Vector3]] = None  # None: seeded spread about the slots
    initial_yaws_rad: Optional[List[float]] = None
    obstacles: List[ObstacleSpec] = field(default_factory=list)
    gains: Dict[str, float] = field(default_factory=dict)      # overrides of the law's paper defaults
    # A tuned set beside the paper's gains, for where these do not give the paper's outcome under
    # our reading (docs/experiments.md): not flown unless asked for with tuned().
    gains_tuned: Optional[Dict[str, float]] = None
    controller: ControllerSpec = field(default_factory=ControllerSpec)
    vehicle: Dict[str, Any] = field(default_factory=dict)      # overrides of QuadrotorParameters
    sensors: Dict[str, Any] = field(default_factory=dict)
    wind: Dict[str, Any] = field(default_factory=dict)
    network: NetworkSpec = field(default_factory=NetworkSpec)
    physics_rate_hz: int = DEFAULT_PHYSICS_RATE_HZ
    record_rate_hz: int = DEFAULT_RECORD_RATE_HZ
    seed: int = DEFAULT_SEED
    description: str = ""

    # ----------------------------------------------------------------------------------------
    @classmethod
    def from_file(cls, path: Union[str, os.PathLike]) -> "Scenario":
        """Reads a YAML scenario; the name defaults to the file's stem. OSError when unreadable."""
        with open(path, encoding="utf-8") as stream:
            source = stream.read()
        try:
            data = yaml.load(source, Loader=_StrictLoader)  # noqa: S506 (a SafeLoader subclass)
        except yaml.YAMLError as error:
            mark = getattr(error, "problem_mark", None)
            where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
            problem = getattr(error, "problem", None) or str(error)
            raise ScenarioError("", os.fspath(path), "a YAML scenario", f"{where}{problem}") from None
        if data is None:
            raise ScenarioError("", os.fspath(path), "a YAML mapping of scenario fields", "the file is empty")
        stem = os.path.splitext(os.path.basename(os.fspath(path)))[0]
        return cls.from_dict(data, default_name=_NAME_PATTERN.match(stem) and stem or "scenario")

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], default_name: str = "scenario") -> "Scenario":
        return _parse_scenario(data, default_name)

    def to_dict(self) -> Dict[str, Any]:
        """Plain types only (YAML/JSON ready); from_dict(to_dict()) gives an equal Scenario."""
        return _scenario_to_dict(self)

    # ----------------------------------------------------------------------------------------
    @property
    def edges(self) -> List[Tuple[int, int]]:
        """Directed edges (j, i): vehicle i hears vehicle j."""
        return topology_edges(self.topology, self.vehicle_count)

    def tuned(self) -> "Scenario":
        """The scenario flown with its gains_tuned over its gains, named NAME-tuned (ScenarioError
        when it has no tuned set)."""
        if self.gains_tuned is None:
            raise ScenarioError("gains_tuned", MISSING, "a tuned set of gains in the scenario")
        gains = {**self.gains, **self.gains_tuned}  # K1/K2 are stored as k1p, k1v, k2p, k2v
        return dataclasses.replace(self, name=f"{self.name}-tuned", gains=gains, gains_tuned=None)

    def vehicle_radius(self) -> float:
        return float(self.vehicle.get("body_radius", 0.25))

    def starting_positions(self, seed: Optional[int] = None) -> np.ndarray:
        """The vehicles' positions at t = 0 (N x 3): the given ones, or the seeded spread."""
        if self.initial_positions is not None:
            return np.asarray(self.initial_positions, dtype=float).reshape(self.vehicle_count, 3)
        return seeded_spread(self.formation.slot_positions(), self.seed if seed is None else seed)


def seeded_spread(slots: np.ndarray, seed: int) -> np.ndarray:
    """Each vehicle near its slot: a seeded uniform random horizontal offset within SPREAD_RADIUS,
    at the slot's altitude. Draws are repeated (same seed, same sequence) until no two starts are
    closer than SPREAD_MINIMUM_SEPARATION, or than the closest two slots when those are closer;
    after SPREAD_ATTEMPTS failures the slots themselves are used."""
    slots = np.asarray(slots, dtype=float)
    count = len(slots)
    generator = np.random.default_rng(seed)
    required = SPREAD_MINIMUM_SEPARATION
    if count > 1:
        required = min(required, float(_minimum_pair_distance(slots)))
    for _ in range(SPREAD_ATTEMPTS):
        radius = SPREAD_RADIUS * np.sqrt(generator.uniform(0.0, 1.0, count))
        angle = generator.uniform(0.0, 2.0 * math.pi, count)
        starts = slots.copy()
        starts[:, 0] += radius * np.cos(angle)
        starts[:, 1] += radius * np.sin(angle)
        if count < 2 or _minimum_pair_distance(starts) >= required:
            return starts
    return slots.copy()


def _minimum_pair_distance(points: np.ndarray) -> float:
    differences = points[:, None, :] - points[None, :, :]
    distances = np.linalg.norm(differences, axis=-1)
    distances[np.diag_indices(len(points))] = np.inf
    return float(distances.min())


def topology_edges(topology: Union[str, List[Tuple[int, int]]], vehicle_count: int) -> List[Tuple[int, int]]:
    """(j, i) edges of 'complete', 'ring' (i hears i-1 and i+1) or an explicit list."""
    if topology == "complete":
        return [(j, i) for i in range(vehicle_count) for j in range(vehicle_count) if j != i]
    if topology == "ring":
        edges: List[Tuple[int, int]] = []
        for i in range(vehicle_count):
            for j in ((i - 1) % vehicle_count, (i + 1) % vehicle_count):
                if j != i and (j, i) not in edges:
                    edges.append((j, i))
        return edges
    return [tuple(edge) for edge in topology]  # type: ignore[misc]


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader that rejects a key given twice in one mapping (PyYAML keeps the last silently)."""


def _construct_mapping_without_duplicates(loader: yaml.SafeLoader, node: yaml.MappingNode) -> dict:
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node)
        if key in seen:
            mark = key_node.start_mark
            raise yaml.constructor.ConstructorError(
                None, None, f"field '{key}' is given twice", mark)
        seen.add(key)
    return loader.construct_mapping(node)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping_without_duplicates)


# -------------------------------------------------------------------------------------------------
# Parsing


def _parse_scenario(data: Any, default_name: str) -> Scenario:
    top = MappingReader(data, "", TOP_LEVEL_FIELDS)
    name = top.take("name", text("a name of letters, digits, '.', '_' or '-' (used as a directory name)",
                                 lambda value: bool(_NAME_PATTERN.match(value))), default_name)
    description = top.take("description", text(), "")
    duration = top.take("duration_s", number("s", strictly_positive=True))
    physics_rate = top.take("physics_rate_hz", integer(minimum=1, unit="Hz"), DEFAULT_PHYSICS_RATE_HZ)
    if physics_rate % 500 != 0:
        raise ScenarioError("physics_rate_hz", physics_rate, "a multiple of 500 (Hz), so that the 250 Hz rate "
                            "loop and the 20 Hz law run at exact divisions of it")
    record_rate = top.take("record_rate_hz", integer(minimum=1, unit="Hz"), DEFAULT_RECORD_RATE_HZ)
    if physics_rate % record_rate != 0:
        raise ScenarioError("record_rate_hz", record_rate, f"a divisor of physics_rate_hz ({physics_rate})")
    seed = top.take("seed", integer(minimum=0, maximum=2**63 - 1), DEFAULT_SEED)

    vehicles = MappingReader(top.take("vehicles", _identity("a mapping with count and initial_positions")),
                             "vehicles", ("count", "initial_positions", "initial_yaws_rad"))
    count = vehicles.take("count", integer(minimum=1))
    initial_positions = vehicles.take("initial_positions",
                                      matrix_rows(3, count, "one [x, y, z] per vehicle, vehicles.count", "m"), None)
    initial_yaws = vehicles.take("initial_yaws_rad",
                                 list_of(number("rad"), length=count, length_name="one per vehicle, vehicles.count"),
                                 None)

    formation = _parse_formation(top.take("formation", _identity("a mapping with offsets or shape, and center")),
                                 count)
    topology = _parse_topology(top.take("topology", _identity("complete, ring or a list of [j, i] edges"),
                                        "complete"), count)
    obstacles = [
        _parse_obstacle(entry, f"obstacles[{index}]")
        for index, entry in enumerate(top.take("obstacles", list_of(_identity("a mapping")), []))
    ]
    gains = _parse_gains(top.take("gains", _identity("a mapping of the law's parameters"), {}))
    gains_tuned = top.take("gains_tuned", _identity("a mapping of the law's parameters"), None)
    gains_tuned = None if gains_tuned is None else _parse_gains(gains_tuned, "gains_tuned")
    controller = _parse_controller(top.take("controller", _identity("a mapping with kind and parameters"), {}))
    vehicle = _parse_fields(top.take("vehicle", _identity("a mapping of QuadrotorParameters fields"), {}),
                            "vehicle", VEHICLE_PARAMETER_PARSERS)
    sensors = _parse_fields(top.take("sensors", _identity("a mapping"), {}), "sensors", SENSOR_FIELDS)
    wind = _parse_fields(top.take("wind", _identity("a mapping"), {}), "wind", WIND_FIELDS)
    network = _parse_network(top.take("network", _identity("a mapping"), {}))
    return Scenario(
        name=name, description=description, duration_s=duration, vehicle_count=count, formation=formation,
        topology=topology, initial_positions=initial_positions, initial_yaws_rad=initial_yaws,
        obstacles=obstacles, gains=gains, gains_tuned=gains_tuned, controller=controller, vehicle=vehicle, sensors=sensors, wind=wind, network=network,
        physics_rate_hz=physics_rate, record_rate_hz=record_rate, seed=seed,
    )


def _identity(description: str):
    def parse(value: Any, path: str) -> Any:
        return value

    parse.description = description  # type: ignore[attr-defined]
    return parse


def _parse_formation(data: Any, count: int) -> FormationSpec:
    reader = MappingReader(data, "formation", ("offsets", "shape", "radius_m", "spacing_m",
                                               "rotation_rate_rad_s", "center"))
    center = MappingReader(reader.take("center", _identity("a mapping with start, velocity, start_time_s")),
                           "formation.center", ("start", "velocity", "start_time_s"))
    start = center.take("start", vector((3,), "m"))
    velocity = center.take("velocity", vector((2, 3), "m/s"), (0.0, 0.0, 0.0))
    start_time = center.take("start_time_s", number("s", minimum=0.0), 0.0)
    rotation_rate = reader.take("rotation_rate_rad_s", number("rad/s"), 0.0)

    offsets_value = reader.take("offsets", _identity("a list of [dx, dy, dz]"), None)
    shape_reader: Optional[MappingReader] = None
    if isinstance(offsets_value, Mapping):
        # offsets: {shape: ..., radius_m: ...} is the same as giving those at formation level.
        if reader.has("shape"):
            raise ScenarioError("formation.shape", reader.data["shape"],
                                "the shape either in formation or in formation.offsets, not both")
        shape_reader = MappingReader(offsets_value, "formation.offsets", ("shape", "radius_m", "spacing_m",
                                                                           "rotation_rate_rad_s"))
        if shape_reader.has("rotation_rate_rad_s"):
            if reader.has("rotation_rate_rad_s"):
                raise ScenarioError("formation.offsets.rotation_rate_rad_s",
                                    shape_reader.data["rotation_rate_rad_s"],
                                    "rotation_rate_rad_s in formation or in formation.offsets, not both")
            rotation_rate = shape_reader.take("rotation_rate_rad_s", number("rad/s"))
    elif reader.has("shape"):
        shape_reader = reader
    elif offsets_value is None:
        raise ScenarioError("formation.offsets", MISSING,
                            "offsets (a list of [dx, dy, dz], one per vehicle) or a shape (" + ", ".join(SHAPES) + ")")

    if shape_reader is None:
        if reader.has("radius_m") or reader.has("spacing_m"):
            key = "radius_m" if reader.has("radius_m") else "spacing_m"
            raise ScenarioError(f"formation.{key}", reader.data[key], "only with formation.shape")
        offsets = list_of(vector((2, 3), "m"), length=count, length_name="one per vehicle, vehicles.count")(
            offsets_value, "formation.offsets")
        return FormationSpec(offsets=offsets, center_start=start, center_velocity=velocity,
                             center_start_time_s=start_time, rotation_rate_rad_s=rotation_rate)

    if offsets_value is not None and shape_reader is reader:
        raise ScenarioError("formation.offsets", offsets_value, "offsets or a shape, not both")
    shape = shape_reader.take("shape", choice(SHAPES))
    size_field = SHAPE_SIZE_FIELD[shape]
    other_field = "spacing_m" if size_field == "radius_m" else "radius_m"
    if shape_reader.has(other_field):
        raise ScenarioError(shape_reader.field_path(other_field), shape_reader.data[other_field],
                            f"{size_field} for a {shape} formation")
    size = shape_reader.take(size_field, number("m", strictly_positive=True))
    offsets = [tuple(float(c) for c in row) for row in shape_offsets(shape, count, size, velocity)]
    return FormationSpec(offsets=offsets, center_start=start, center_velocity=velocity,  # type: ignore[arg-type]
                         center_start_time_s=start_time, rotation_rate_rad_s=rotation_rate, shape=shape,
                         size_m=size)


def _parse_topology(value: Any, count: int) -> Union[str, List[Tuple[int, int]]]:
    if isinstance(value, str):
        return choice(TOPOLOGIES)(value, "topology")
    index = integer(minimum=0, maximum=count - 1)
    edge_parser = list_of(index, length=2, length_name="[j, i]: vehicle i hears vehicle j")
    edges = list_of(edge_parser)(value, "topology")
    seen = set()
    result = []
    for position, (j, i) in enumerate(edges):
        path = f"topology[{position}]"
        if j == i:
            raise ScenarioError(path, [j, i], "an edge between two different vehicles")
        if (j, i) in seen:
            raise ScenarioError(path, [j, i], "each edge once")
        seen.add((j, i))
        result.append((j, i))
    return result


def _parse_obstacle(data: Any, path: str) -> ObstacleSpec:
    reader = MappingReader(data, path, OBSTACLE_FIELDS)
    quadrotor = reader.take("quadrotor", boolean(), False)
    shape = reader.take("shape", choice(OBSTACLE_SHAPES), "sphere" if quadrotor else MISSING)
    # Cylinders stand on the ground, so their centre may be [x, y]; other shapes need a height.
    point = vector((2, 3) if shape == "cylinder" else (3,), "m")
    waypoints = reader.take("waypoints", list_of(point, minimum_length=2), None)
    if waypoints is not None and reader.has("center"):
        raise ScenarioError(f"{path}.center", reader.data["center"],
                            "no center when waypoints are given (the first waypoint is the start)")
    if waypoints is not None and reader.has("velocity"):
        raise ScenarioError(f"{path}.velocity", reader.data["velocity"], "either velocity or waypoints, not both")
    center = waypoints[0] if waypoints is not None else reader.take("center", point)
    velocity = reader.take("velocity", vector((2, 3), "m/s"), None)
    for key in ("speed", "loop"):
        if waypoints is None and reader.has(key):
            raise ScenarioError(f"{path}.{key}", reader.data[key], "only with waypoints")
    speed = reader.take("speed", number("m/s", strictly_positive=True), 1.0 if waypoints is not None else None)
    loop = reader.take("loop", boolean(), False)
    start_time = reader.take("start_time_s", number("s", minimum=0.0), 0.0)

    radius = height = half_extents = None
    if shape == "box":
        for key in ("radius", "height"):
            if reader.has(key):
                raise ScenarioError(f"{path}.{key}", reader.data[key], "half_extents for a box, not radius or height")
        half_extents = reader.take("half_extents", vector((3,), "m", element=_positive))
    else:
        if reader.has("half_extents"):
            raise ScenarioError(f"{path}.half_extents", reader.data["half_extents"], f"radius for a {shape}")
        radius = reader.take("radius", number("m", strictly_positive=True),
                             QUADROTOR_OBSTACLE_RADIUS if quadrotor else MISSING)
        if shape == "sphere" and reader.has("height"):
            raise ScenarioError(f"{path}.height", reader.data["height"], "height only for a cylinder")
        height = reader.take("height", number("m", strictly_positive=True), None)
    return ObstacleSpec(shape=shape, center=center, radius=radius, height=height, half_extents=half_extents,
                        velocity=velocity, waypoints=waypoints, speed=speed, loop=loop, start_time_s=start_time,
                        quadrotor=quadrotor)


def _parse_gains(data: Any, path: str = "gains") -> Dict[str, float]:
    reader = MappingReader(data, path, LAW_PARAMETER_NAMES + tuple(GAIN_MATRIX_ALIASES))
    gains: Dict[str, float] = {}
    for name, parser in LAW_PARAMETER_PARSERS.items():
        if reader.has(name):
            gains[name] = reader.take(name, parser)
    for alias, (position_gain, velocity_gain) in GAIN_MATRIX_ALIASES.items():
        if not reader.has(alias):
            continue
        for component in (position_gain, velocity_gain):
            if component in gains:
                raise ScenarioError(f"{path}.{component}", gains[component], f"either {alias} or {component}, not both")
        pair = reader.take(alias, vector((2,), element=_finite, pad_to=2))
        gains[position_gain], gains[velocity_gain] = pair
    return gains


def _parse_controller(data: Any) -> ControllerSpec:
    if not isinstance(data, Mapping):
        raise ScenarioError("controller", data, "a mapping with kind (" + ", ".join(CONTROLLER_KINDS) + ")")
    kind = data.get("kind", "paper")
    kind = choice(CONTROLLER_KINDS)(kind, "controller.kind") if kind is not None else "paper"
    parsers = CONTROLLER_PARAMETER_PARSERS[kind]
    if kind == "paper":
        extra = [key for key in data if key != "kind"]
        if extra:
            where = f"gains.{extra[0]}" if extra[0] in LAW_PARAMETER_PARSERS else "gains"
            raise ScenarioError(f"controller.{extra[0]}", data[extra[0]],
                                f"no other field for kind paper (the law's parameters go under {where})")
    reader = MappingReader(data, "controller", ("kind",) + tuple(parsers))
    parameters = {name: reader.take(name, parser) for name, parser in parsers.items() if reader.has(name)}
    return ControllerSpec(kind=kind, parameters=parameters)


def _parse_fields(data: Any, path: str, parsers: Mapping[str, Any]) -> Dict[str, Any]:
    reader = MappingReader(data, path, tuple(parsers))
    return {name: reader.take(name, parser) for name, parser in parsers.items() if reader.has(name)}


def _parse_network(data: Any) -> NetworkSpec:
    reader = MappingReader(data, "network", NETWORK_FIELDS)
    defaults = NetworkSpec()
    return NetworkSpec(
        latency_ms=reader.take("latency_ms", number("ms", minimum=0.0), defaults.latency_ms),
        jitter_ms=reader.take("jitter_ms", number("ms", minimum=0.0), defaults.jitter_ms),
        loss=reader.take("loss", _probability, defaults.loss),
        burst_enter_probability=reader.take("burst_enter_probability", _probability,
                                            defaults.burst_enter_probability),
        burst_exit_probability=reader.take("burst_exit_probability", _probability, defaults.burst_exit_probability),
        burst_loss_probability=reader.take("burst_loss_probability", _probability, defaults.burst_loss_probability),
        range_m=reader.take("range_m", number("m, or null for unlimited", strictly_positive=True), None),
        neighbour_timeout_s=reader.take("neighbour_timeout_s", number("s", strictly_positive=True), None),
    )


# -------------------------------------------------------------------------------------------------
# Back to plain types


def _plain(value: Any) -> Any:
    if isinstance(value, tuple):
        return [_plain(item) for item in value]
    if isinstance(value, list):
        return [_plain(item) for item in value]
    if isinstance(value, dict):
        return {key: _plain(item) for key, item in value.items()}
    if isinstance(value, np.generic):
        return value.item()
    return value


def _scenario_to_dict(scenario: Scenario) -> Dict[str, Any]:
    formation = scenario.formation
    formation_dict: Dict[str, Any] = {}
    if formation.shape is not None:
        formation_dict["shape"] = formation.shape
        formation_dict[SHAPE_SIZE_FIELD[formation.shape]] = formation.size_m
    else:
        formation_dict["offsets"] = _plain(formation.offsets)
    formation_dict["rotation_rate_rad_s"] = formation.rotation_rate_rad_s
    formation_dict["center"] = {"start": _plain(formation.center_start),
                                "velocity": _plain(formation.center_velocity),
                                "start_time_s": formation.center_start_time_s}
    vehicles: Dict[str, Any] = {"count": scenario.vehicle_count}
    if scenario.initial_positions is not None:
        vehicles["initial_positions"] = _plain(scenario.initial_positions)
    if scenario.initial_yaws_rad is not None:
        vehicles["initial_yaws_rad"] = _plain(scenario.initial_yaws_rad)
    obstacles = []
    for obstacle in scenario.obstacles:
        entry: Dict[str, Any] = {"shape": obstacle.shape}
        if obstacle.waypoints is None:
            entry["center"] = _plain(obstacle.center)
        for key in ("radius", "height", "half_extents", "velocity", "waypoints", "speed"):
            value = getattr(obstacle, key)
            if value is not None:
                entry[key] = _plain(value)
        if obstacle.waypoints is not None:
            entry["loop"] = obstacle.loop
        entry["start_time_s"] = obstacle.start_time_s
        entry["quadrotor"] = obstacle.quadrotor
        obstacles.append(entry)
    topology = scenario.topology if isinstance(scenario.topology, str) else _plain(scenario.topology)
    result: Dict[str, Any] = {
        "name": scenario.name,
        "description": scenario.description,
        "duration_s": scenario.duration_s,
        "physics_rate_hz": scenario.physics_rate_hz,
        "record_rate_hz": scenario.record_rate_hz,
        "seed": scenario.seed,
        "vehicles": vehicles,
        "formation": formation_dict,
        "topology": topology,
        "obstacles": obstacles,
        "gains": _plain(dict(scenario.gains)),
        "vehicle": _plain(dict(scenario.vehicle)),
        "sensors": _plain(dict(scenario.sensors)),
        "wind": _plain(dict(scenario.wind)),
        "network": _plain(dataclasses.asdict(scenario.network)),
    }
    if scenario.gains_tuned is not None:
        result["gains_tuned"] = _plain(dict(scenario.gains_tuned))
    if scenario.controller != ControllerSpec():
        result["controller"] = {"kind": scenario.controller.kind, **_plain(dict(scenario.controller.parameters))}
    return result
