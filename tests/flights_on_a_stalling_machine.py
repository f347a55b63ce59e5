"""Real-time flights on a machine that itself stops now and then. The host of this project's VM
stops both CPUs for tens, sometimes hundreds, of milliseconds (docs/runtime.md, Machine stalls), and
no process meets a deadline through that. The stall witness (SCHED_DEADLINE, above every loop) says
when the machine stopped. A flight it calls disturbed is flown again, up to a number of flights;
the timing budgets then hold the runtime to what it alone can be blamed for: the budget itself plus
the deadlines the witnessed stalls can have cost (machine_stalls.deadlines_the_stalls_explain)."""

from __future__ import annotations

import warnings
from typing import Any, Callable, Dict, List, Optional, Tuple

from pigeonlcm.runtime.machine_stalls import deadlines_the_stalls_explain, describe_machine_stalls

FLIGHTS_BEFORE_GIVING_UP = 4
LAW_PERIOD_MS = 50.0
RATE_PERIOD_MS = 4.0


def machine_stalls_of(summary: Optional[dict]) -> Optional[dict]:
    return summary.get("machine_stalls") if summary else None


def fly_on_an_undisturbed_machine(
    fly: Callable[[int], Tuple[Any, Optional[dict]]], flights: int = FLIGHTS_BEFORE_GIVING_UP
) -> Tuple[Any, List[str]]:
    """fly(attempt) -> (result, summary or None). Returns the result of the first flight the machine
    did not disturb, else of the last, and the witness's line for every flight."""
    reports = []
    for attempt in range(flights):
        result, summary = fly(attempt)
        stalls = machine_stalls_of(summary)
        reports.append(describe_machine_stalls(stalls))
        if not (stalls and stalls.get("disturbed")):
            break
        warnings.warn(f"flight {attempt + 1} of {flights} flown again: {reports[-1]}", stacklevel=2)
    return result, reports


def timing_allowances(summary: dict) -> Dict[str, float]:
    """What the machine's witnessed stalls excuse in one flight: law deadlines (a stall shorter than
    half the law's period cannot make it miss one), rate-loop deadlines, and milliseconds of
    neighbour-state age (a stalled sender or receiver ages every state by the stall)."""
    stalls = machine_stalls_of(summary)
    assert stalls is not None, "no stall witness ran (pigeon-stall-witness beside the executables, --realtime)"
    assert "error" not in stalls, stalls
    return {
        "law_deadlines": deadlines_the_stalls_explain(stalls, LAW_PERIOD_MS, shortest_ms=LAW_PERIOD_MS / 2),
        "rate_deadlines": deadlines_the_stalls_explain(stalls, RATE_PERIOD_MS),
        "age_ms": stalls["largest_ms"] if stalls["stall_count"] else 0.0,
    }
