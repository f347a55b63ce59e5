"""`pigeon-swarm log plot`: the paths, inter-vehicle distances, obstacle clearance and loop timing
of a recorded flight, gathered from its GROUND_TRUTH, OBSTACLES and LOOP_TIMING messages (one
sample per message kept)."""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import numpy as np

from pigeonlcm.analysis.figures import finish_plot, vehicle_colours
from pigeonlcm.logs.events import decode_event
from pigeonlcm.messages.event_log import LogReader
from pigeonlcm.messages.types import (
    TypeRegistry,
)

# ---------------------------------------------------------------------------------------------- plot


@dataclass
class FlightRecord:
    """What the plots need, gathered in one pass: ground truth per sample (vehicles in use),
    obstacle footprints from the first OBSTACLES message, loop timing per (sender, loop)."""

    times: List[float] = field(default_factory=list)
    positions: List[np.ndarray] = field(default_factory=list)
    references: List[np.ndarray] = field(default_factory=list)
    clearances: List[np.ndarray] = field(default_factory=list)
    obstacles: Optional[List[Tuple[float, float, float]]] = None
    loop_timing: Dict[Tuple[str, str], Dict[str, List[float]]] = field(default_factory=dict)


GROUND_TRUTH_CHANNEL = "GROUND_TRUTH"
OBSTACLES_CHANNEL = "OBSTACLES"
LOOP_TIMING_PATTERN = re.compile(r"LOOP_TIMING_(.+)")
LOOP_TIMING_FIELDS = (
    "wake_latency_p50_us",
    "wake_latency_p99_us",
    "wake_latency_max_us",
    "compute_p50_us",
    "compute_p99_us",
    "compute_max_us",
    "overruns",
    "periods",
)
NO_OBSTACLE_CLEARANCE = 1e8  # the plant reports 1e9 when there are no obstacles


def gather_flight(path: str, registry: TypeRegistry) -> FlightRecord:
    record = FlightRecord()
    origin: Optional[int] = None
    with LogReader(path) as reader:
        for event in reader:
            if origin is None:
                origin = event.timestamp
            channel = event.channel
            timing_match = LOOP_TIMING_PATTERN.fullmatch(channel)
            if channel not in (GROUND_TRUTH_CHANNEL, OBSTACLES_CHANNEL) and timing_match is None:
                continue
            decoded = decode_event(event, registry)
            message = decoded.message
            if message is None:
                continue
            log_time = (event.timestamp - origin) / 1e6
            if channel == GROUND_TRUTH_CHANNEL and "position" in message:
                count = int(message.get("vehicle_count", len(message["position"])))
                record.times.append(float(message.get("flight_time", log_time)))
                record.positions.append(np.asarray(message["position"][:count], dtype=float))
                if "reference_position" in message:
                    record.references.append(np.asarray(message["reference_position"][:count], dtype=float))
                if "obstacle_clearance" in message:
                    record.clearances.append(np.asarray(message["obstacle_clearance"][:count], dtype=float))
            elif channel == OBSTACLES_CHANNEL and record.obstacles is None and "centre" in message:
                count = int(message.get("obstacle_count", len(message["centre"])))
                radii = message.get("horizontal_radius", message.get("radius", [0.0] * count))
                record.obstacles = [
                    (message["centre"][index][0], message["centre"][index][1], radii[index]) for index in range(count)
                ]
            elif timing_match is not None and "loops" in message:
                sender = timing_match.group(1)
                loops = message["loops"][: int(message.get("loop_count", len(message["loops"])))]
                for loop in loops:
                    series = record.loop_timing.setdefault((sender, str(loop.get("name", "?"))), {"t": []})
                    series["t"].append(log_time)
                    for name in LOOP_TIMING_FIELDS:
                        series.setdefault(name, []).append(float(loop.get(name, math.nan)))
    return record


def _ground_truth_array(samples: List[np.ndarray]) -> np.ndarray:
    """(T, N, k) from per-sample arrays whose vehicle count may change (padded with NaN)."""
    vehicles = max(sample.shape[0] for sample in samples)
    width = samples[0].shape[1] if samples[0].ndim > 1 else None
    shape = (len(samples), vehicles) + ((width,) if width else ())
    array = np.full(shape, np.nan)
    for index, sample in enumerate(samples):
        array[index, : sample.shape[0]] = sample
    return array


def _figure(width: float = 7.0, height: float = 5.0, rows: int = 1):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width, height), dpi=120)
    FigureCanvasAgg(figure)
    return figure, [figure.add_subplot(rows, 1, row + 1) for row in range(rows)]


def _save(figure, path: str) -> str:
    figure.tight_layout()
    figure.savefig(path)
    return path


PLOT_FILES = ("paths.png", "inter_vehicle_distance.png", "obstacle_clearance.png", "loop_timing.png")


def plot_flight(record: FlightRecord, directory: str, title: str) -> Tuple[List[str], List[str]]:
    """Writes the plots the record has data for; returns (files written, notes on what was not)."""
    written: List[str] = []
    notes: List[str] = []
    if record.positions:
        times = np.asarray(record.times)
        positions = _ground_truth_array(record.positions)
        written.append(_plot_paths(record, positions, os.path.join(directory, "paths.png"), title))
        if positions.shape[1] >= 2:
            written.append(
                _plot_distances(times, positions, os.path.join(directory, "inter_vehicle_distance.png"), title)
            )
        else:
            notes.append("one vehicle: no inter-vehicle distance")
        if record.clearances:
            clearances = _ground_truth_array(record.clearances)
            if np.nanmin(clearances, initial=np.inf) < NO_OBSTACLE_CLEARANCE:
                written.append(
                    _plot_clearance(times, clearances, os.path.join(directory, "obstacle_clearance.png"), title)
                )
            else:
                notes.append("no obstacles: no obstacle clearance")
    else:
        notes.append(f"no decodable {GROUND_TRUTH_CHANNEL} messages: no paths, distances or clearances")
    if record.loop_timing:
        written.append(_plot_loop_timing(record, os.path.join(directory, "loop_timing.png"), title))
    else:
        notes.append("no decodable LOOP_TIMING_* messages: no loop timing")
    return written, notes


def _plot_paths(record: FlightRecord, positions: np.ndarray, path: str, title: str) -> str:
    from matplotlib.patches import Circle

    figure, (axes,) = _figure(7.0, 6.0)
    count = positions.shape[1]
    for vehicle, colour in enumerate(vehicle_colours(count)):
        axes.plot(
            positions[:, vehicle, 0],
            positions[:, vehicle, 1],
            color=colour,
            lw=1.2,
            label=f"vehicle {vehicle}" if count <= 10 else None,
        )
        first = np.flatnonzero(np.isfinite(positions[:, vehicle, 0]))
        if first.size:
            axes.plot(
                *positions[first[0], vehicle, :2],
                marker="D",
                color=colour,
                markeredgecolor="black",
                ls="none",
                label="start" if vehicle == 0 else None,
            )
    if record.references:
        references = _ground_truth_array(record.references)
        for vehicle in range(references.shape[1]):
            axes.plot(
                references[:, vehicle, 0],
                references[:, vehicle, 1],
                color="grey",
                lw=0.6,
                ls="--",
                label="reference" if vehicle == 0 else None,
            )
    for number, (x, y, radius) in enumerate(record.obstacles or []):
        axes.add_patch(
            Circle((x, y), radius, color="dimgrey", alpha=0.5, label="obstacle (first pose)" if number == 0 else None)
        )
    axes.set_aspect("equal", adjustable="datalim")
    axes.autoscale_view()
    return finish_plot(figure, axes, path, f"{title}: paths (ground truth)", "y (m)", "x (m)")


def _plot_distances(times: np.ndarray, positions: np.ndarray, path: str, title: str) -> str:
    from pigeonlcm.analysis.metrics import pairwise_distances

    figure, (axes,) = _figure()
    distances = pairwise_distances(positions)
    count = positions.shape[1]
    pairs = list(zip(*np.triu_indices(count, k=1)))
    for column, (first, second) in enumerate(pairs):
        axes.plot(
            times, distances[:, column], lw=0.8, alpha=0.7, label=f"{first}-{second}" if len(pairs) <= 6 else None
        )
    axes.plot(times, np.nanmin(distances, axis=1), color="black", lw=1.8, label="smallest")
    axes.set_ylim(bottom=0.0)
    return finish_plot(
        figure,
        axes,
        path,
        f"{title}: inter-vehicle distance (ground truth)",
        "distance between centres (m)",
        "flight time (s)",
    )


def _plot_clearance(times: np.ndarray, clearances: np.ndarray, path: str, title: str) -> str:
    figure, (axes,) = _figure()
    clearances = np.where(clearances < NO_OBSTACLE_CLEARANCE, clearances, np.nan)
    for vehicle, colour in enumerate(vehicle_colours(clearances.shape[1])):
        axes.plot(
            times,
            clearances[:, vehicle],
            color=colour,
            lw=1.0,
            label=f"vehicle {vehicle}" if clearances.shape[1] <= 10 else None,
        )
    axes.axhline(0.0, color="tab:red", lw=1.0, label="surface")
    return finish_plot(
        figure,
        axes,
        path,
        f"{title}: obstacle clearance (ground truth)",
        "centre to nearest obstacle surface (m)",
        "flight time (s)",
    )


def _plot_loop_timing(record: FlightRecord, path: str, title: str) -> str:
    loops = sorted({loop for _, loop in record.loop_timing})
    figure, axes_list = _figure(8.0, 2.6 * len(loops) + 0.6, rows=len(loops))
    for axes, loop in zip(axes_list, loops):
        senders = sorted(sender for sender, name in record.loop_timing if name == loop)
        for sender, colour in zip(senders, vehicle_colours(len(senders))):
            series = record.loop_timing[(sender, loop)]
            axes.plot(series["t"], series["wake_latency_p99_us"], color=colour, lw=1.2, label=sender)
            axes.plot(series["t"], series["wake_latency_max_us"], color=colour, lw=0.8, ls=":")
            axes.plot(series["t"], series["compute_p99_us"], color=colour, lw=1.0, ls="--")
        overruns = {sender: record.loop_timing[(sender, loop)]["overruns"][-1] for sender in senders}
        axes.set_yscale("symlog", linthresh=10.0)
        axes.set_ylabel("µs (cumulative)")
        axes.set_title(
            f"{loop} loop — overruns by sender: "
            + ", ".join(f"{sender}: {count:.0f}" for sender, count in overruns.items()),
            fontsize=9,
        )
        axes.grid(True, alpha=0.3)
        axes.legend(loc="upper left", fontsize=6, ncol=min(len(senders), 8), title="sender", title_fontsize=6)
    axes_list[-1].set_xlabel("log time (s)")
    figure.suptitle(
        f"{title}: loop timing (LOOP_TIMING_*) — solid: wake-up latency p99, dotted: wake-up max, dashed: compute p99",
        fontsize=9,
    )
    return _save(figure, path)
