"""The JSON configuration that the runtime's C++ processes (pigeon-plant-node, pigeon-vehicle-node)
read, made from a Scenario. It is the scenario's `_core.SimulationConfig` (built by
simulation.to_simulation_config, the one scenario -> core conversion) written field by field with
the C++ structs' own names, so a default (a gain, a motor constant) has one source: the C++ core.

The top-level fields are those of docs/launch.md and /work/prompts/runtime_contract.md; the C++
side (cpp/runtime/src/runtime_config_json.cpp) rejects unknown keys. The network model's and the
recorder's settings are not part of it: in the runtime the network is LCM itself."""

from __future__ import annotations

import json
import math
import os
import re
from typing import Any, Dict, Optional

import numpy as np

from pigeonlcm.scenario import Scenario, ScenarioError

# Top-level fields of the runtime configuration, in the order they are written.
RUNTIME_CONFIG_FIELDS = (
    "vehicle_count",
    "initial_positions",
    "initial_yaws",
    "duration",
    "physics_rate_hz",
    "seed",
    "neighbour_timeout",
    "formation",
    "edges",
    "obstacles",
    "law",
    "safety_filter",
    "safety",
    "vehicle",
    "sensors",
    "wind",
)
CONFIG_FILE_NAME = "config.json"


def _snake_case(name: str) -> str:
    return re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "_", name).lower()


def _bound_fields(value: Any):
    """The read-write attributes of a pybind11 struct binding (def_readwrite / def_property with a
    setter), in declaration order; read-only (computed) properties are not configuration."""
    names = []
    for klass in reversed(type(value).__mro__):
        for name, attribute in vars(klass).items():
            if isinstance(attribute, property) and attribute.fset is not None and not name.startswith("_"):
                if name not in names:
                    names.append(name)
    return names


def plain(value: Any, path: str = "config") -> Any:
    """value as JSON types: numbers, strings, lists and objects; pybind11 enums as their snake_case
    names ("ConstantVelocity" -> "constant_velocity"); bound structs as objects of their fields.
    Non-finite numbers are errors (JSON has none), naming the field."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if not math.isfinite(number):
            raise ValueError(f"{path}: {number}: expected a finite number (JSON has no infinity)")
        return number
    if isinstance(value, str):
        return value
    if isinstance(value, np.ndarray):
        return [plain(item, f"{path}[{index}]") for index, item in enumerate(value.tolist())]
    if isinstance(value, (list, tuple)):
        return [plain(item, f"{path}[{index}]") for index, item in enumerate(value)]
    if isinstance(value, dict):
        return {str(key): plain(item, f"{path}.{key}") for key, item in value.items()}
    if hasattr(type(value), "__members__") and hasattr(value, "name"):  # a pybind11 enum
        return _snake_case(str(value.name))
    fields = _bound_fields(value)
    if not fields:
        raise TypeError(f"{path}: {type(value).__name__}: expected a number, a vector or a bound struct")
    return {name: plain(getattr(value, name), f"{path}.{name}") for name in fields}


def config_to_dict(config: Any) -> Dict[str, Any]:
    """The runtime configuration of a `_core.SimulationConfig`."""
    return {name: plain(getattr(config, name), name) for name in RUNTIME_CONFIG_FIELDS}


def runtime_config(scenario: Scenario, seed: Optional[int] = None) -> Dict[str, Any]:
    """The runtime configuration of a scenario (checked by the core first: ScenarioError, naming the
    scenario's field, when it rejects it)."""
    from pigeonlcm.sim.lockstep import as_scenario, to_simulation_config, validate_config

    checked = as_scenario(scenario)
    config = to_simulation_config(checked, seed)
    validate_config(config)
    return config_to_dict(config)


def write_runtime_config(scenario: Scenario, path: str, seed: Optional[int] = None) -> Dict[str, Any]:
    """Writes the runtime configuration to path (JSON, atomically) and returns it."""
    data = runtime_config(scenario, seed)
    temporary = f"{path}.tmp{os.getpid()}"
    with open(temporary, "w", encoding="utf-8") as stream:
        json.dump(data, stream, indent=1, allow_nan=False)
        stream.write("\n")
    os.replace(temporary, path)
    return data


def resized_scenario(scenario: Scenario, vehicle_count: int) -> Scenario:
    """The scenario flown by vehicle_count vehicles. Same count: the scenario itself. Otherwise the
    formation must be a named shape (explicit offsets and initial positions are per vehicle): the
    shape is kept and a polygon's or circle's radius grows so that neighbouring slots stay at least
    as far apart as in the original; starting positions become the seeded spread about the new
    slots and the topology, when it is an explicit edge list, becomes "complete"."""
    if vehicle_count == scenario.vehicle_count:
        return scenario
    if vehicle_count < 1:
        raise ScenarioError("vehicles.count", vehicle_count, "at least one vehicle")
    formation = scenario.formation
    if formation.shape is None:
        raise ScenarioError(
            "formation.offsets",
            f"{scenario.vehicle_count} offsets",
            f"a formation shape to fly {vehicle_count} vehicles (this scenario gives one offset per "
            f"vehicle for {scenario.vehicle_count}); edit its vehicles.count and offsets instead",
        )
    data = scenario.to_dict()
    data["vehicles"] = {"count": vehicle_count}
    if formation.shape in ("polygon", "circle") and formation.size_m is not None:
        original_chord = 2.0 * math.sin(math.pi / max(scenario.vehicle_count, 2))
        new_chord = 2.0 * math.sin(math.pi / max(vehicle_count, 2))
        data["formation"]["radius_m"] = max(formation.size_m, formation.size_m * original_chord / new_chord)
    if not isinstance(scenario.topology, str):
        data["topology"] = "complete"
    return Scenario.from_dict(data, default_name=scenario.name)


def with_duration(scenario: Scenario, duration_s: Optional[float]) -> Scenario:
    """The scenario with its duration replaced (None: unchanged)."""
    if duration_s is None or duration_s == scenario.duration_s:
        return scenario
    data = scenario.to_dict()
    data["duration_s"] = duration_s
    return Scenario.from_dict(data, default_name=scenario.name)


def write_scenario_file(scenario: Scenario, path: str, seed: Optional[int] = None) -> None:
    """The scenario as flown (with the seed that overrides its own) as YAML, beside a run's log."""
    import yaml

    data = scenario.to_dict()
    if seed is not None:
        data["seed"] = seed
    with open(path, "w", encoding="utf-8") as stream:
        yaml.safe_dump(data, stream, sort_keys=False, default_flow_style=None)
