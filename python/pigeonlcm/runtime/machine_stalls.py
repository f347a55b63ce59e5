"""The machine's own stalls during a run, as pigeon-stall-witness measured them: one SCHED_DEADLINE
thread per CPU, waking every millisecond, above every SCHED_FIFO loop and exempt from the kernel's
real-time throttling (so the runtime's own overload does not show up here). Such a thread late by
tens of milliseconds means the machine stopped (on a virtual machine, its host), and every
deadline missed then is the machine's, not the runtime's. The launcher runs the witness with --realtime; summary.json
carries what it saw under `machine_stalls`."""

from __future__ import annotations

import json
import math
import os
from typing import Any, Dict, Optional

WITNESS_FILE_NAME = "stall-witness.json"
# One period of the fastest loop (the rate loop's 4 ms): a stall that long can miss one of its deadlines.
STALL_THRESHOLD_MS = 4
# The machine disturbed a run when its stalls alone could break a timing budget of the tests: one
# stall this long can miss the law's 50 ms deadline, or the stalls together would overrun this
# share of the 4 ms rate-loop periods (half the tests' 1 % budget).
DISTURBING_STALL_MS = 40.0
DISTURBING_RATE_PERIOD_SHARE = 0.005
RATE_PERIOD_MS = 4.0


def read_machine_stalls(directory: str) -> Optional[Dict[str, Any]]:
    """The witness's report in directory, condensed; None when no witness ran. Stall times are in s
    after the witness started."""
    path = os.path.join(directory, WITNESS_FILE_NAME)
    try:
        with open(path, encoding="utf-8") as stream:
            report = json.load(stream)
        start = float(report["monotonic_start_s"])
        stalls = sorted(
            (
                {
                    "cpu": int(cpu["cpu"]),
                    "seconds_after_start": round(float(stall["monotonic_s"]) - start, 3),
                    "late_ms": round(float(stall["late_ms"]), 3),
                }
                for cpu in report["cpus"]
                for stall in cpu["stalls"]
            ),
            key=lambda stall: stall["seconds_after_start"],
        )
        largest = float(report["largest_late_ms"])
        duration_s = max(float(report["monotonic_end_s"]) - start, 1e-9)
        # Periods a stall of L ms overruns: ceil(L / 4 ms); per watching thread, the worst of them.
        stalled_periods = max(
            (
                sum(math.ceil(float(stall["late_ms"]) / RATE_PERIOD_MS) for stall in cpu["stalls"])
                for cpu in report["cpus"]
            ),
            default=0,
        )
        stalled_share = stalled_periods / (duration_s * 1000.0 / RATE_PERIOD_MS)
        return {
            "witness": f"{len(report['cpus'])} threads, {report['scheduling']}",
            "problems": list(report["problems"]),
            "threshold_ms": float(report["threshold_ms"]),
            "stall_count": int(report["stall_count"]),
            "largest_ms": largest,
            "stalled_rate_period_share": stalled_share,
            "disturbed": largest >= DISTURBING_STALL_MS or stalled_share >= DISTURBING_RATE_PERIOD_SHARE,
            "wakeup_latency_us": {str(cpu["cpu"]): cpu["wakeup_latency_us"] for cpu in report["cpus"]},
            "stalls": stalls,
        }
    except FileNotFoundError:
        return None
    except (OSError, ValueError, KeyError, TypeError) as error:
        return {"error": f"{path}: {type(error).__name__}: {error}"}


def deadlines_the_stalls_explain(stalls: Optional[Dict[str, Any]], period_ms: float, shortest_ms: float = 0.0) -> int:
    """How many deadlines of a loop with this period the machine's stalls can have made it miss, at
    most: a stall L ms late spans ceil(L / period) deadlines and can push the work of one more past
    its deadline. Stalls shorter than shortest_ms count for none. Every CPU's stalls count, since a
    loop's thread can run on any of them; 0 without a readable report."""
    if not stalls or "error" in stalls:
        return 0
    return sum(
        math.ceil(stall["late_ms"] / period_ms) + 1 for stall in stalls["stalls"] if stall["late_ms"] >= shortest_ms
    )


def describe_machine_stalls(stalls: Optional[Dict[str, Any]]) -> str:
    """One line for the launcher's report."""
    if stalls is None:
        return "machine stalls: not measured (no stall witness; it runs with --realtime)"
    if "error" in stalls:
        return f"machine stalls: the witness's report is unreadable ({stalls['error']})"
    line = (
        f"machine stalls (the witness, {stalls['witness']}): {stalls['stall_count']} of "
        f"{stalls['threshold_ms']:g} ms or more, largest {stalls['largest_ms']:.1f} ms"
    )
    if stalls["disturbed"]:
        line += (
            f" - the machine itself stopped long enough to break a timing budget alone ({DISTURBING_STALL_MS:g} ms "
            f"at once, or {DISTURBING_RATE_PERIOD_SHARE:.1%} of the 4 ms periods): deadlines missed then are "
            "not the runtime's"
        )
    if stalls["problems"]:
        line += "; " + "; ".join(stalls["problems"])
    return line
