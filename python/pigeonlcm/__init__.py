"""pigeonlcm: distributed formation tracking with collision and obstacle avoidance for quadrotor
swarms (Qi et al., IEEE RA-L 2022), with a hard-real-time C++ core (pigeonlcm._core)."""

from pigeonlcm import _core  # noqa: F401 (the C++ core, loaded first: pigeonlcm._core is public)
from pigeonlcm.scenario import Scenario
from pigeonlcm.scenario.schema import ScenarioError
from pigeonlcm.sim.lockstep import SimulationResult, simulate

__version__ = "0.1.0"

__all__ = ["Scenario", "ScenarioError", "SimulationResult", "simulate", "__version__"]
