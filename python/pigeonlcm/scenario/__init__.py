"""Scenarios: the YAML description of one experiment (vehicles, formation, topology, obstacles,
gains, vehicle, sensors, wind, network) read into checked dataclasses (model, parsing, schema,
fields, specs), the formation shapes, whole-scenario transforms, and the scenarios that ship with
the package (packaged). The format is documented in docs/scenarios.md."""

from pigeonlcm.scenario.fields import (
    CONTROLLER_KINDS,
    LAW_PARAMETER_NAMES,
    SENSOR_FIELDS,
    VEHICLE_PARAMETER_NAMES,
    WIND_FIELDS,
)
from pigeonlcm.scenario.model import Scenario
from pigeonlcm.scenario.safety import SAFETY_FILTERS, SafetySpec
from pigeonlcm.scenario.schema import ScenarioError
from pigeonlcm.scenario.specs import (
    ControllerSpec,
    FormationSpec,
    NetworkSpec,
    ObstacleSpec,
    seeded_spread,
    topology_edges,
)

__all__ = [
    "Scenario",
    "ScenarioError",
    "FormationSpec",
    "ObstacleSpec",
    "NetworkSpec",
    "ControllerSpec",
    "SafetySpec",
    "SAFETY_FILTERS",
    "LAW_PARAMETER_NAMES",
    "VEHICLE_PARAMETER_NAMES",
    "SENSOR_FIELDS",
    "WIND_FIELDS",
    "CONTROLLER_KINDS",
    "seeded_spread",
    "topology_edges",
]
