"""A launched flight's record, built as its log is read (flight_log.py): each ground-truth sample,
in flight-time order, with what each vehicle's telemetry and the obstacle lists held at its time
(flight_tracks.py), goes to the core's metrics accumulators at once, in blocks (every sample, as
`simulate` computes them as it flies) and into the stored record, which stays within the
scenario's record_budget_mb as simulate's does: past the budget every other stored sample is
dropped and the stride doubles (the last sample is always kept). So a long flight's summary
holds its metrics exactly, its arrays at a coarser stride, and memory bounded by the budget plus
two numbers per sample (the formation error's series, which the metrics keep)."""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from pigeonlcm.runtime.flight_tracks import HELD_TELEMETRY, NO_OBSTACLE_CLEARANCE, ObstacleTrack, Rows, TelemetryTrack

BYTES_PER_MEGABYTE = 1e6  # as the lockstep recording counts its budget
METRICS_BLOCK_SAMPLES = 256


class FlightRecord:
    """on_sample(row) for GroundTruthTrack: row (1 + 13 N) of N vehicles, extended by the held
    telemetry (len(HELD_TELEMETRY) N: each column for every vehicle) and obstacle centres (3 K).
    metric_groups: name -> the vehicle ids whose metrics to accumulate (ascending; all vehicles for
    the whole swarm); metric_settings: MetricsAccumulator's keywords but vehicle_count;
    with_clearances: whether the clearances count in the metrics (a scenario with obstacles)."""

    def __init__(
        self,
        vehicle_count: int,
        telemetry: Dict[int, TelemetryTrack],
        obstacles: ObstacleTrack,
        budget_mb: float,
        metric_groups: Optional[Dict[str, Sequence[int]]] = None,
        metric_settings: Optional[Dict[str, Any]] = None,
        with_clearances: bool = True,
    ) -> None:
        self.vehicle_count = vehicle_count
        self.telemetry = telemetry
        self.obstacles = obstacles
        self.budget_bytes = float(budget_mb) * BYTES_PER_MEGABYTE
        self.stride = 1
        self.samples = 0
        self.rows: Optional[Rows] = None
        self._last: Optional[np.ndarray] = None
        self._obstacle_count = 0
        settings = dict(metric_settings or {})
        self._with_clearances = with_clearances
        self.groups = {name: list(vehicles) for name, vehicles in (metric_groups or {}).items()}
        self._accumulators: Dict[str, Any] = {}
        if self.groups:
            from pigeonlcm import _core

            self._accumulators = {
                name: _core.MetricsAccumulator(len(vehicles), **settings)
                for name, vehicles in self.groups.items()
                if vehicles
            }
        self._block: List[np.ndarray] = []

    def _held_telemetry(self, time_s: float) -> np.ndarray:
        held = np.zeros((len(HELD_TELEMETRY), self.vehicle_count))
        for vehicle, track in self.telemetry.items():
            if 0 <= vehicle < self.vehicle_count and track.samples:
                held[:, vehicle] = track.held.at(time_s)
        return held.ravel()

    def __call__(self, row: np.ndarray) -> None:
        time_s = float(row[0])
        if self.samples == 0:  # the reordering window has let the first obstacle lists in by now
            self._obstacle_count = self.obstacles.count or 0
        if self.obstacles.held is not None and self.obstacles.count == self._obstacle_count:
            centres = self.obstacles.held.at(time_s)
        else:
            centres = np.full((self._obstacle_count, 3), np.nan)
        full = np.concatenate([row, self._held_telemetry(time_s), centres.ravel()])
        if self.rows is None:
            self.rows = Rows(len(full))
        if self.samples % self.stride == 0:
            self.rows.append(full)
            if self.rows.nbytes > self.budget_bytes and len(self.rows) > 2:
                self.rows.thin()
                self.stride *= 2
        self._last = full
        self._last_index = self.samples
        self.samples += 1
        if self._accumulators:
            self._block.append(full)
            if len(self._block) == METRICS_BLOCK_SAMPLES:
                self._feed()

    def _feed(self) -> None:
        if not self._block:
            return
        columns = self.columns(np.stack(self._block))
        self._block = []
        for name, accumulator in self._accumulators.items():
            vehicles = self.groups[name]
            accumulator.add(
                columns["times"],
                columns["positions"][:, vehicles],
                columns["velocities"][:, vehicles],
                columns["reference_positions"][:, vehicles],
                columns["obstacle_clearances"][:, vehicles] if self._with_clearances else None,
                columns["detected"][:, vehicles].astype(np.int32),
                columns["collision"][:, vehicles].astype(np.int32),
            )

    def columns(self, rows: np.ndarray) -> Dict[str, np.ndarray]:
        """Full rows (T, width) split into named arrays: times (T,), positions, velocities,
        roll_pitch_yaw, reference_positions (T, N, 3), obstacle_clearances (T, N) (+inf without
        obstacles), each HELD_TELEMETRY column (T, N) and obstacle_centres (T, K, 3)."""
        count = self.vehicle_count
        out: Dict[str, np.ndarray] = {"times": rows[:, 0]}
        names = ("positions", "velocities", "roll_pitch_yaw", "reference_positions")
        for k, name in enumerate(names):
            out[name] = rows[:, 1 + 3 * count * k : 1 + 3 * count * (k + 1)].reshape(-1, count, 3)
        clearances = rows[:, 1 + 12 * count : 1 + 13 * count].copy()
        clearances[clearances >= NO_OBSTACLE_CLEARANCE] = np.inf
        out["obstacle_clearances"] = clearances
        first = 1 + 13 * count
        for k, name in enumerate(HELD_TELEMETRY):
            out[name] = rows[:, first + count * k : first + count * (k + 1)]
        first += len(HELD_TELEMETRY) * count
        out["obstacle_centres"] = rows[:, first:].reshape(len(rows), self._obstacle_count, 3)
        return out

    def finish(self) -> Dict[str, Any]:
        """The stored record's columns (with the last sample) and, per metric group, the core's
        metrics dictionary of every sample (None for a group without vehicles or samples)."""
        self._feed()
        if self.rows is None:
            return {"columns": None, "metrics": {name: None for name in self.groups}, "stride": 1}
        stored = self.rows.array()
        if self._last_index % self.stride != 0:
            stored = np.concatenate([stored, self._last[None]])
        self.rows = None
        metrics = {
            name: (self._accumulators[name].finish() if name in self._accumulators else None) for name in self.groups
        }
        return {"columns": self.columns(stored), "metrics": metrics, "stride": self.stride}
