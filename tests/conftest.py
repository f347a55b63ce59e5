"""Shared fixtures: the repository's paths and a small valid scenario to mutate. And the rule
that, with PIGEON_REQUIRE_ALL_TESTS=1 (.ci/run sets it), a skipped test is a failure unless its
reason is one of the optional skips named below (docs/testing.md)."""

from __future__ import annotations

import copy
import os
import pathlib

import pytest
from hypothesis import settings

# The property tests check values, not speed: hypothesis's 200 ms per-example deadline failed a
# law property under a loaded CI machine (the whole machine slowed, not the law; the law's time
# is asserted in cpp/control/tests/test_law_step_time.cpp).
settings.register_profile("pigeonlcm", deadline=None)
settings.load_profile("pigeonlcm")

TESTS = pathlib.Path(__file__).resolve().parent
REPOSITORY = TESTS.parent
SCENARIOS = REPOSITORY / "scenarios"

REQUIRE_ALL_TESTS_VARIABLE = "PIGEON_REQUIRE_ALL_TESTS"
# The only skips allowed under PIGEON_REQUIRE_ALL_TESTS=1: a fragment of the skip reason and why a
# machine that runs the suite may lack it. Keep this list short and in step with docs/testing.md.
ALLOWED_OPTIONAL_SKIPS = {
    "real-time throttling is off on this kernel": "a kernel setting (sched_rt_runtime_us = -1), not a set-up step",
    "ffmpeg is not installed": "MP4 animations only; tools/setup.sh installs ffmpeg when asked (PIGEON_SETUP_FFMPEG=1)",
}


def _require_all_tests() -> bool:
    return os.environ.get(REQUIRE_ALL_TESTS_VARIABLE, "") not in ("", "0")


def _skip_reason(report) -> str:
    longrepr = report.longrepr
    if isinstance(longrepr, tuple) and len(longrepr) == 3:
        return str(longrepr[2])
    return str(longrepr)


def _fail_a_disallowed_skip(report) -> None:
    if not (_require_all_tests() and report.skipped) or hasattr(report, "wasxfail"):
        return
    reason = _skip_reason(report)
    if any(allowed in reason for allowed in ALLOWED_OPTIONAL_SKIPS):
        return
    report.outcome = "failed"
    report.longrepr = (
        f"{REQUIRE_ALL_TESTS_VARIABLE}=1 and this would have skipped: {reason}\n"
        "Install what it needs (tools/setup.sh), run as root for the namespace tests, or name the skip "
        "as optional in tests/conftest.py and docs/testing.md."
    )


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    _fail_a_disallowed_skip(outcome.get_result())


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    outcome = yield
    _fail_a_disallowed_skip(outcome.get_result())


_SMALL_SCENARIO = {
    "name": "small",
    "duration_s": 4.0,
    "vehicles": {"count": 3},
    "formation": {
        "shape": "triangle",
        "spacing_m": 2.0,
        "center": {"start": [0.0, 0.0, 2.0], "velocity": [0.0, -1.0, 0.0], "start_time_s": 1.0},
    },
    "topology": "complete",
    "obstacles": [
        {"shape": "cylinder", "center": [0.0, -6.0], "radius": 0.3},
        {"quadrotor": True, "center": [4.0, -3.0, 2.0], "velocity": [-1.0, 0.0]},
    ],
}


@pytest.fixture
def small_scenario_dict():
    """A valid three-vehicle scenario as YAML would give it; each test gets its own copy."""
    return copy.deepcopy(_SMALL_SCENARIO)


@pytest.fixture
def scenarios_directory() -> pathlib.Path:
    return SCENARIOS


@pytest.fixture
def standin_bin(tmp_path):
    """A directory with stand-ins for the three executables (tests/launch_standins.py)."""
    import sys

    from pigeonlcm.runtime.processes import EXECUTABLES

    directory = tmp_path / "bin"
    directory.mkdir()
    for role, name in EXECUTABLES.items():
        script = directory / name
        script.write_text(f'#!/bin/sh\nexec {sys.executable} {TESTS / "launch_standins.py"} {role} "$@"\n')
        script.chmod(0o755)
    return directory


@pytest.fixture
def namespace():
    """A private network namespace with multicast on its loopback, removed afterwards (needs root)."""
    from pigeonlcm.runtime.netns import NetworkNamespace

    with NetworkNamespace() as created:
        yield created
