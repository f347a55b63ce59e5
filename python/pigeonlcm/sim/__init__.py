"""The deterministic lockstep simulator: a scenario through the C++ core (`simulate`) into a
SimulationResult (lockstep)."""
