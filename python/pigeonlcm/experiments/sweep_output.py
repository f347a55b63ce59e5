"""The output of a sweep: sweep.json with its heatmaps (figures.py), and the table printed per
grid cell."""

from __future__ import annotations

import json
import os
from typing import List, Optional

from pigeonlcm.experiments.figures import save_sweep_plots
from pigeonlcm.experiments.sweep import SweepResult


def write_sweep(result: SweepResult, directory: str) -> List[str]:
    """sweep.json and the heatmaps (or, for one axis, line plots) into directory."""
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "sweep.json"), "w", encoding="utf-8") as stream:
        json.dump(result.to_dict(), stream, indent=1)
        stream.write("\n")
    return [os.path.join(directory, "sweep.json")] + save_sweep_plots(result, directory)


def format_sweep_table(result: SweepResult) -> str:
    """One line per grid cell: its parameters, success rate, worst separations, mean recovery."""
    names = [axis.name for axis in result.axes]
    header = names + ["success", "min v-v (m)", "min v-o (m)", "recovery (s)", "regain (s)"]
    rows = [header]
    for cell in result.cells:
        summary = cell.summary
        rows.append(
            [f"{cell.parameters[name]:g}" for name in names]
            + [
                f"{summary['success_rate']:.2f}",
                _show(summary["min_inter_vehicle_distance_m"]["worst"]),
                _show(summary["min_obstacle_clearance_m"]["worst"]),
                _show(summary["formation_recovery_time_s"]["mean"]),
                _show(summary["regain_time_s"]["mean"]),
            ]
        )
    widths = [max(len(row[column]) for row in rows) for column in range(len(header))]
    return "\n".join("  ".join(value.rjust(width) for value, width in zip(row, widths)) for row in rows)


def _show(value: Optional[float]) -> str:
    return "-" if value is None else f"{value:.3f}"
