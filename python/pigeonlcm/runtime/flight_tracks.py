"""What the flight summary keeps of a log's streams, reduced as each message is read (flight_log.py).
The ground truth is put in flight-time order through a short reordering window (REORDER_SAMPLES)
and each sample handed on at once (flight_record.py) with what the telemetry and the obstacle
lists held at its time; of the telemetry the aggregates (modes, failsafe entries, neighbours heard,
the filter's totals, a histogram of neighbour ages) are running figures; of each stream the last
message is kept. So none of this grows with the flight's length: a few kB per vehicle, the window
and one decoded message."""

from __future__ import annotations

import bisect
import heapq
import math
from collections import defaultdict
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from pigeonlcm.runtime.quantile_histogram import QuantileHistogram

FLIGHT_WAITING = 0  # sensor_sample_t.FLIGHT_WAITING: the plant's physics frozen before COMMAND start
NO_OBSTACLE_CLEARANCE = 1e8  # ground_truth_t.obstacle_clearance is 1e9 when there are no obstacles
# controller_telemetry_t.MODE_*: the failsafe's two modes.
FAILSAFE_MODES = (2, 3)
CHUNK_ROWS = 4096
CHUNK_BYTES = 1 << 20
# Ground-truth samples held back to be put in flight-time order (5 s at 50 Hz): a sample logged
# later than this many after one of a later flight time is dropped, as a repeated time is.
REORDER_SAMPLES = 256
# Values a HeldValue keeps for times not asked yet, at most (a log whose ground truth stopped).
HELD_PENDING_LIMIT = 4096


class Rows:
    """Rows of `width` float64 values, appended one at a time into chunks of CHUNK_ROWS rows or of
    about CHUNK_BYTES, whichever is fewer."""

    def __init__(self, width: int) -> None:
        self.width = width
        self.chunk_rows = max(16, min(CHUNK_ROWS, CHUNK_BYTES // (8 * max(1, width))))
        self._chunks: List[np.ndarray] = []
        self._current = np.empty((self.chunk_rows, width))
        self._used = 0
        self._rows_before = 0  # in self._chunks

    def append(self, values: Any) -> None:
        if self._used == self.chunk_rows:
            self._chunks.append(self._current)
            self._rows_before += self._used
            self._current = np.empty((self.chunk_rows, self.width))
            self._used = 0
        self._current[self._used] = values
        self._used += 1

    def __len__(self) -> int:
        return self._rows_before + self._used

    @property
    def nbytes(self) -> int:
        """The bytes of the rows held (not of the chunk being filled beyond them)."""
        return 8 * self.width * len(self)

    def thin(self) -> None:
        """Keeps every other row (the first, the third, ...)."""
        kept = self.array()[::2].copy()
        self._chunks = [kept]
        self._rows_before = len(kept)
        self._current = np.empty((self.chunk_rows, self.width))
        self._used = 0

    def chunks(self) -> List[np.ndarray]:
        """The rows in order, as (rows, width) arrays (views, no copy)."""
        return self._chunks + [self._current[: self._used]]

    def array(self) -> np.ndarray:
        """Every row, as one (rows, width) array."""
        return np.concatenate(self.chunks(), axis=0)


def _padded(values: Any, count: int, width: int) -> np.ndarray:
    """The first count entries of an LCM array (rows of width values; width 0: scalars), zeros
    after the message's own entries when it has fewer."""
    found = np.asarray(values, dtype=float)
    shape = (count, width) if width else (count,)
    if found.shape[:1] == (0,):
        return np.zeros(shape)
    found = found.reshape((-1, width) if width else (-1,))[:count]
    if len(found) == count:
        return found
    padded = np.zeros(shape)
    padded[: len(found)] = found
    return padded


GROUND_TRUTH_ROWS = ("position", "velocity", "roll_pitch_yaw", "reference_position")


class GroundTruthTrack:
    """The plant's GROUND_TRUTH handed to on_sample(row) in flight-time order, one sample per time:
    row = flight time, then for the first `vehicle_count` vehicles position, velocity, attitude,
    reference (3 N each) and obstacle clearance (N). Of the waiting phase before COMMAND start
    (physics frozen) only the last sample before the flight's first is handed on, first."""

    def __init__(self, vehicle_count: Optional[int], on_sample: Callable[[np.ndarray], None]) -> None:
        self.vehicle_count = vehicle_count
        self.on_sample = on_sample
        self._waiting: Optional[np.ndarray] = None
        self._held: List[Tuple[float, int, np.ndarray]] = []
        self._arrivals = 0
        self._last_time: Optional[float] = None
        self.dropped = 0  # samples of a time already handed on (repeated, or later than the window)
        self.last: Optional[Any] = None  # the last ground_truth_t in log order (its cumulative counters)

    def _row(self, message: Any) -> np.ndarray:
        count = self.vehicle_count
        parts = [np.array([float(message.flight_time)])]
        parts += [_padded(getattr(message, name), count, 3).ravel() for name in GROUND_TRUTH_ROWS]
        parts.append(_padded(message.obstacle_clearance, count, 0))
        return np.concatenate(parts)

    def add(self, message: Any) -> None:
        self.last = message
        if self.vehicle_count is None:
            self.vehicle_count = int(message.vehicle_count)
        if int(message.flight_state) == FLIGHT_WAITING:
            if self._last_time is None:
                self._waiting = self._row(message)
        elif math.isfinite(message.flight_time):
            heapq.heappush(self._held, (float(message.flight_time), self._arrivals, self._row(message)))
            self._arrivals += 1
            if len(self._held) > REORDER_SAMPLES:
                self._hand_on(heapq.heappop(self._held)[2])

    def _hand_on_waiting(self) -> None:
        """The waiting sample first, once, if there was one and nothing was handed on yet."""
        if self._last_time is None and self._waiting is not None:
            self._last_time = float(self._waiting[0])
            self.on_sample(self._waiting)

    def _hand_on(self, row: np.ndarray) -> None:
        self._hand_on_waiting()
        if self._last_time is not None and not row[0] > self._last_time:
            self.dropped += 1
            return
        self._last_time = float(row[0])
        self.on_sample(row)

    def finish(self) -> None:
        """Hands on the samples still held (at the end of the log)."""
        while self._held:
            self._hand_on(heapq.heappop(self._held)[2])
        self._hand_on_waiting()


class HeldValue:
    """A stream's value held (zero-order) at given times: values arrive in any order with their
    time, and at(t) gives the last of those of time <= t (of equal times the one that came last),
    `before` until there is one. Times asked must not decrease; a value that comes for a time
    already asked about is used from the next asked time on."""

    def __init__(self, before: np.ndarray) -> None:
        self.current = before
        self._pending: List[Tuple[float, int, np.ndarray]] = []
        self._arrivals = 0

    def add(self, time_s: float, value: np.ndarray) -> None:
        bisect.insort(self._pending, (time_s, self._arrivals, value), key=lambda entry: entry[:2])
        self._arrivals += 1
        if len(self._pending) > HELD_PENDING_LIMIT:  # no time asked for long (no ground truth): stay bounded
            self.current = self._pending.pop(0)[2]

    @property
    def waiting(self) -> int:
        """Values come for times not asked yet."""
        return len(self._pending)

    def at(self, time_s: float) -> np.ndarray:
        taken = 0
        while taken < len(self._pending) and self._pending[taken][0] <= time_s:
            taken += 1
        if taken:
            self.current = self._pending[taken - 1][2]
            del self._pending[:taken]
        return self.current


class ObstacleTrack:
    """The OBSTACLES lists with a finite flight time: the centres (K, 3) of the first list's K
    obstacles held at the ground truth's times (NaN before the first; lists of another count are
    left out)."""

    def __init__(self) -> None:
        self.count: Optional[int] = None
        self.held: Optional[HeldValue] = None

    def add(self, message: Any) -> None:
        if not math.isfinite(message.flight_time):
            return
        count = int(message.obstacle_count)
        if self.count is None:
            self.count = count
            self.held = HeldValue(np.full((count, 3), np.nan))
        if count == self.count:
            self.held.add(float(message.flight_time), _padded(message.centre, count, 3))


# Per vehicle, what the telemetry holds between the law's 20 Hz ticks at a ground-truth time.
HELD_TELEMETRY = (
    "detected",
    "collision",
    "commanded_x",
    "commanded_y",
    "commanded_z",
    "safety_acted",
    "safety_active_constraints",
    "safety_correction",
    "safety_relaxed",
)
_ACTED, _CORRECTION, _RELAXED = (
    HELD_TELEMETRY.index(name) for name in ("safety_acted", "safety_correction", "safety_relaxed")
)


def filtered(message: Any) -> bool:
    """The safety filter ran at this law tick (False for version 1 telemetry, which has no filter)."""
    return bool(getattr(message, "safety_enabled", False))


class TelemetryTrack:
    """One vehicle's TELEMETRY_<I>: the row of HELD_TELEMETRY held for the ground truth's times;
    the ages (s) of the neighbours' states it reports (not its own, not those never heard) as a
    histogram, the neighbours it ever heard, its modes (ticks per mode value), its entries into the
    failsafe, the filter's totals over the ticks it ran; and its last message."""

    def __init__(self, vehicle: int) -> None:
        self.vehicle = vehicle
        self.held = HeldValue(np.zeros(len(HELD_TELEMETRY)))
        self.neighbour_ages = QuantileHistogram()
        self.heard: set = set()
        self.modes: Dict[int, int] = defaultdict(int)
        self.failsafe_times: List[float] = []
        self._in_failsafe = False
        self.last: Optional[Any] = None
        self.samples = 0
        self.filter_totals = {"steps": 0, "acted_steps": 0, "relaxed_steps": 0, "correction_sum": 0.0}
        self._last_episodes: Tuple[float, int] = (
            -math.inf,
            0,
        )  # (flight time, relaxed episodes) of the latest filtered tick

    def add(self, message: Any) -> None:
        self.samples += 1
        self.last = message
        count = int(message.vehicle_count)
        age = np.asarray(message.neighbour_age, dtype=float)[:count]
        self.heard.update(int(other) for other in np.flatnonzero(age >= 0.0))
        age = np.delete(age, self.vehicle) if 0 <= self.vehicle < count else age
        self.neighbour_ages.add(age[age >= 0.0])
        mode = int(message.mode)
        self.modes[mode] += 1
        time_s = float(message.flight_time)
        if mode in FAILSAFE_MODES and not self._in_failsafe:
            self.failsafe_times.append(time_s)
        self._in_failsafe = mode in FAILSAFE_MODES
        is_filtered = filtered(message)
        # What the cascade was given: the filter's u when it ran (version 2 telemetry), else U.
        commanded: Sequence[float] = (
            getattr(message, "safe_acceleration", message.acceleration) if is_filtered else message.acceleration
        )
        held = np.array(
            (
                float(message.detected_obstacle_count),
                float(message.collision_active_count),
                *(float(value) for value in commanded),
                float(getattr(message, "safety_acted", 0)),
                float(getattr(message, "safety_active_constraints", 0)),
                float(getattr(message, "safety_correction", 0)),
                float(getattr(message, "safety_relaxed", 0)),
            )
        )
        if not math.isnan(time_s):
            self.held.add(time_s, held)
        if is_filtered:
            totals = self.filter_totals
            totals["steps"] += 1
            totals["acted_steps"] += int(held[_ACTED] != 0.0)
            totals["relaxed_steps"] += int(held[_RELAXED] != 0.0)
            totals["correction_sum"] += float(held[_CORRECTION])
            if time_s >= self._last_episodes[0]:
                self._last_episodes = (time_s, int(getattr(message, "safety_relaxed_episodes", 0)))

    @property
    def relaxed_episodes(self) -> int:
        """The relaxed episodes the filter counted by its latest tick (0 if it never ran)."""
        return self._last_episodes[1]
