"""The scenarios that ship with the package: the repository's scenarios/*.yaml, installed as the
package data pigeonlcm/scenario/data (the wheel's CMake install step; tools/dev_pythonpath.sh links
it in a development layout)."""

from __future__ import annotations

import importlib.resources
import pathlib
from typing import List

PACKAGED_DIRECTORY = "data"


def packaged_scenario_directory() -> pathlib.Path:
    """The directory of the shipped scenario files (it may be missing in a bare source tree)."""
    return pathlib.Path(str(importlib.resources.files("pigeonlcm.scenario") / PACKAGED_DIRECTORY))


def packaged_scenario_names() -> List[str]:
    """The file names of the shipped scenarios, sorted."""
    directory = packaged_scenario_directory()
    return sorted(path.name for path in directory.glob("*.yaml")) if directory.is_dir() else []


def packaged_scenario_path(name: str) -> str:
    """The path of the shipped scenario file `name` (e.g. four-square-static.yaml)."""
    return str(packaged_scenario_directory() / name)
