"""The scenario's `safety` field: which safety filter runs after the controller in each vehicle's
20 Hz slot (none, or the barrier filter of docs/safety-filter.md) and its distances. The default,
none, leaves the controller alone as the paper describes it."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Dict, Optional

from pigeonlcm.scenario.schema import MappingReader, ScenarioError, choice, number

SAFETY_FILTERS = ("none", "barrier")
SAFETY_FIELDS = ("filter", "separation_m", "clearance_m", "gamma", "range_m")


@dataclass(frozen=True)
class SafetySpec:
    filter: str = "none"
    separation_m: float = 0.8  # centre to centre between two vehicles
    clearance_m: float = 0.4  # vehicle centre to obstacle surface
    gamma: float = 4.0  # 1/s, how fast the barrier may be approached
    range_m: float = 5.0  # neighbours and obstacle surfaces farther away are ignored

    @property
    def enabled(self) -> bool:
        return self.filter == "barrier"

    def with_filter(self, name: str) -> "SafetySpec":
        """This spec with the filter named (ScenarioError for a name not in SAFETY_FILTERS)."""
        return dataclasses.replace(self, filter=choice(SAFETY_FILTERS)(name, "safety.filter"))


def parse_safety(data: Any) -> SafetySpec:
    reader = MappingReader(data, "safety", SAFETY_FIELDS)
    defaults = SafetySpec()
    return SafetySpec(
        filter=reader.take("filter", choice(SAFETY_FILTERS), defaults.filter),
        separation_m=reader.take("separation_m", number("m", strictly_positive=True), defaults.separation_m),
        clearance_m=reader.take("clearance_m", number("m", strictly_positive=True), defaults.clearance_m),
        gamma=reader.take("gamma", number("1/s", strictly_positive=True), defaults.gamma),
        range_m=reader.take("range_m", number("m", strictly_positive=True), defaults.range_m),
    )


def safety_to_dict(safety: SafetySpec) -> Optional[Dict[str, Any]]:
    """The field in plain types, or None when it is the default (so it is left out)."""
    return None if safety == SafetySpec() else dataclasses.asdict(safety)


def check_safety_name(name: Optional[str]) -> Optional[str]:
    """A --safety / safety= argument checked against SAFETY_FILTERS (None passes)."""
    if name is not None and name not in SAFETY_FILTERS:
        raise ScenarioError("safety", name, "one of " + ", ".join(SAFETY_FILTERS))
    return name
