"""The swarm panel's state of `pigeon-swarm spy`: per vehicle its position, mode, neighbour ages and
loop health, and the plant's, from GROUND_TRUTH, NEIGHBOUR_STATE, TELEMETRY_<i>, LOOP_TIMING_<i> and
HEARTBEAT; the large messages kept as bytes and decoded when asked for."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

from pigeonlcm.messages.types import MessageDecodeError, MessageType, TypeRegistry, json_compatible
from pigeonlcm.spy.channels import STALE_SECONDS


@dataclass
class LoopHealth:
    """One loop of a LOOP_TIMING_<i> message (cumulative since the process started)."""

    name: str
    period_us: float
    periods: int
    overruns: int
    skipped: int
    wake_latency_p50_us: float
    wake_latency_p99_us: float
    wake_latency_max_us: float
    compute_p99_us: float
    compute_max_us: float

    def as_dict(self) -> Dict[str, Any]:
        return {
            "period_us": self.period_us,
            "periods": self.periods,
            "overruns": self.overruns,
            "skipped": self.skipped,
            "wake_latency_p50_us": self.wake_latency_p50_us,
            "wake_latency_p99_us": self.wake_latency_p99_us,
            "wake_latency_max_us": self.wake_latency_max_us,
            "compute_p99_us": self.compute_p99_us,
            "compute_max_us": self.compute_max_us,
        }


def loop_health(message: Dict[str, Any]) -> List[LoopHealth]:
    """The loops in use of a decoded loop_timing_t."""
    loops = []
    for entry in message["loops"][: max(0, int(message["loop_count"]))]:
        loops.append(
            LoopHealth(
                entry["name"],
                entry["period_us"],
                entry["periods"],
                entry["overruns"],
                entry["skipped"],
                entry["wake_latency_p50_us"],
                entry["wake_latency_p99_us"],
                entry["wake_latency_max_us"],
                entry["compute_p99_us"],
                entry["compute_max_us"],
            )
        )
    return loops


@dataclass
class VehicleStatus:
    vehicle: int
    position: Optional[List[float]] = None  # m
    position_source: Optional[str] = None  # the channel it came from
    position_age: Optional[float] = None  # s
    mode: Optional[str] = None  # controller_telemetry_t.MODE_* in lower case
    mode_source: Optional[str] = None
    sensors_fresh: Optional[bool] = None
    # s since each neighbour's last accepted state, as the vehicle reports it (index = vehicle id;
    # None for itself and for a neighbour never heard)
    neighbour_ages: Optional[List[Optional[float]]] = None
    rejected_messages: Optional[int] = None
    telemetry_age: Optional[float] = None  # s since its newest TELEMETRY_<i>
    loops: List[LoopHealth] = field(default_factory=list)
    loop_timing_age: Optional[float] = None
    heartbeat_age: Optional[float] = None

    def as_dict(self) -> Dict[str, Any]:
        return json_compatible(
            {
                "id": self.vehicle,
                "position": self.position,
                "position_source": self.position_source,
                "position_age_s": self.position_age,
                "mode": self.mode,
                "mode_source": self.mode_source,
                "sensors_fresh": self.sensors_fresh,
                "neighbour_ages_s": self.neighbour_ages,
                "rejected_messages": self.rejected_messages,
                "telemetry_age_s": self.telemetry_age,
                "loop_health": {loop.name: loop.as_dict() for loop in self.loops},
                "loop_timing_age_s": self.loop_timing_age,
                "heartbeat_age_s": self.heartbeat_age,
            }
        )


@dataclass
class PlantStatus:
    flight_time: Optional[float] = None  # s, from the newest GROUND_TRUTH
    flight_state: Optional[str] = None
    vehicle_count: Optional[int] = None
    smallest_separation: Optional[float] = None  # m, between vehicle centres, now
    ground_truth_age: Optional[float] = None
    loops: List[LoopHealth] = field(default_factory=list)
    heartbeat_age: Optional[float] = None

    def as_dict(self) -> Dict[str, Any]:
        return json_compatible(
            {
                "flight_time_s": self.flight_time,
                "flight_state": self.flight_state,
                "vehicle_count": self.vehicle_count,
                "smallest_separation_m": self.smallest_separation,
                "ground_truth_age_s": self.ground_truth_age,
                "loop_health": {loop.name: loop.as_dict() for loop in self.loops},
                "heartbeat_age_s": self.heartbeat_age,
            }
        )


@dataclass
class _Newest:
    """The newest payload of one source, decoded on first use."""

    channel: str
    time: float
    data: bytes
    message_type: MessageType
    _decoded: Optional[Dict[str, Any]] = None
    _failed: bool = False

    def message(self) -> Optional[Dict[str, Any]]:
        if self._decoded is None and not self._failed:
            try:
                self._decoded = self.message_type.decode(self.data)
            except MessageDecodeError:
                self._failed = True
        return self._decoded


def _constant_names(message_type: Optional[MessageType], prefix: str) -> Dict[int, str]:
    if message_type is None:
        return {}
    cls = message_type.message_class
    return {int(getattr(cls, name)): name[len(prefix) :].lower() for name in dir(cls) if name.startswith(prefix)}


class SwarmModel:
    """Per vehicle (and for the plant) the newest of what the swarm panel shows. Recognises the
    messages by type, not by channel name, and the vehicle by the message's own id field."""

    def __init__(self, registry: TypeRegistry) -> None:
        self.mode_names = _constant_names(registry.by_name("controller_telemetry_t"), "MODE_")
        self.flight_state_names = _constant_names(registry.by_name("sensor_sample_t"), "FLIGHT_")
        self.ground_truth: Optional[_Newest] = None
        self.neighbour_states: Dict[int, Tuple[float, str, Any]] = {}  # sender -> (time, channel, object)
        self.telemetry: Dict[int, _Newest] = {}
        self.loop_timing: Dict[int, _Newest] = {}  # sender id (-1: the plant)
        self.heartbeats: Dict[Tuple[str, int], float] = {}
        self._telemetry_by_channel: Dict[str, _Newest] = {}
        self._loop_timing_by_channel: Dict[str, _Newest] = {}

    def observe(
        self, channel: str, receive_time: float, data: bytes, message_type: Optional[MessageType], decoded: Any = None
    ) -> None:
        """One message; `decoded` is its lcm-gen object when the caller has decoded it already."""
        if message_type is None:
            return
        kind = message_type.short_name
        if kind == "ground_truth_t":
            self.ground_truth = _Newest(channel, receive_time, data, message_type)
        elif kind in ("controller_telemetry_t", "loop_timing_t"):
            # keyed by channel until decoded (the sender id is inside); see _by_sender
            table = self._telemetry_by_channel if kind == "controller_telemetry_t" else self._loop_timing_by_channel
            table[channel] = _Newest(channel, receive_time, data, message_type)
        elif kind in ("neighbour_state_t", "heartbeat_t"):
            if decoded is None:
                try:
                    decoded = message_type.decode_object(data)
                except MessageDecodeError:
                    return
            if kind == "neighbour_state_t":
                self.neighbour_states[int(decoded.sender_id)] = (receive_time, channel, decoded)
            else:
                self.heartbeats[(decoded.process_name, int(decoded.sender_id))] = receive_time

    def _by_sender(self, table: Dict[str, _Newest], field_name: str) -> Dict[int, Tuple[_Newest, Dict[str, Any]]]:
        """The newest decodable message of each sender among the channels of table."""
        senders: Dict[int, Tuple[_Newest, Dict[str, Any]]] = {}
        for newest in table.values():
            message = newest.message()
            if message is None:
                continue
            sender = int(message[field_name])
            if sender not in senders or senders[sender][0].time < newest.time:
                senders[sender] = (newest, message)
        return senders

    def _ground_truth(self) -> Optional[Tuple[_Newest, Dict[str, Any]]]:
        message = self.ground_truth.message() if self.ground_truth is not None else None
        return (self.ground_truth, message) if self.ground_truth is not None and message is not None else None

    def vehicle_ids(self) -> List[int]:
        ids = set(self.neighbour_states)
        ids.update(self._by_sender(self._telemetry_by_channel, "vehicle_id"))
        ids.update(sender for sender in self._by_sender(self._loop_timing_by_channel, "sender_id") if sender >= 0)
        ids.update(sender for (_, sender) in self.heartbeats if sender >= 0)
        truth = self._ground_truth()
        if truth is not None:
            ids.update(range(max(0, min(int(truth[1]["vehicle_count"]), len(truth[1]["position"])))))
        return sorted(ids)

    def vehicles(self, now: float) -> List[VehicleStatus]:
        telemetry = self._by_sender(self._telemetry_by_channel, "vehicle_id")
        timing = self._by_sender(self._loop_timing_by_channel, "sender_id")
        truth = self._ground_truth()
        statuses = []
        for vehicle in self.vehicle_ids():
            status = VehicleStatus(vehicle)
            self._position(status, vehicle, now, truth, telemetry.get(vehicle))
            if vehicle in telemetry:
                newest, message = telemetry[vehicle]
                status.telemetry_age = now - newest.time
                status.mode = self.mode_names.get(int(message["mode"]), str(message["mode"]))
                status.mode_source = newest.channel
                status.sensors_fresh = bool(message["sensors_fresh"])
                ages = message["neighbour_age"]
                count = max(0, min(int(message["vehicle_count"]), len(ages)))
                status.neighbour_ages = [
                    None if other == vehicle or ages[other] < 0 else float(ages[other]) for other in range(count)
                ]
                status.rejected_messages = sum(int(message[name]) for name in message if name.startswith("rejected_"))
            elif vehicle in self.neighbour_states:
                _, channel, state = self.neighbour_states[vehicle]
                status.mode = self.mode_names.get(int(state.mode), str(state.mode))
                status.mode_source = channel
            if vehicle in timing:
                newest, message = timing[vehicle]
                status.loops = loop_health(message)
                status.loop_timing_age = now - newest.time
            status.heartbeat_age = self._heartbeat_age(vehicle, now)
            statuses.append(status)
        return statuses

    def _heartbeat_age(self, sender: int, now: float) -> Optional[float]:
        times = [time_ for (_, heard), time_ in self.heartbeats.items() if heard == sender]
        return now - max(times) if times else None

    def _position(
        self,
        status: VehicleStatus,
        vehicle: int,
        now: float,
        truth: Optional[Tuple[_Newest, Dict[str, Any]]],
        telemetry: Optional[Tuple[_Newest, Dict[str, Any]]],
    ) -> None:
        """Ground truth when it is fresh, else the vehicle's own neighbour state, else its telemetry
        (else the newest of them)."""
        candidates: List[Tuple[float, str, Any]] = []
        if truth is not None and vehicle < int(truth[1]["vehicle_count"]):
            candidates.append((truth[0].time, truth[0].channel, truth[1]["position"][vehicle]))
        if vehicle in self.neighbour_states:
            receive_time, channel, state = self.neighbour_states[vehicle]
            candidates.append((receive_time, channel, state.position))
        if telemetry is not None:
            candidates.append((telemetry[0].time, telemetry[0].channel, telemetry[1]["position"]))
        if not candidates:
            return
        fresh = [candidate for candidate in candidates if now - candidate[0] <= STALE_SECONDS]
        receive_time, channel, position = (fresh or sorted(candidates, key=lambda item: -item[0]))[0]
        status.position = [float(value) for value in position]
        status.position_source = channel
        status.position_age = now - receive_time

    def plant(self, now: float) -> Optional[PlantStatus]:
        timing = self._by_sender(self._loop_timing_by_channel, "sender_id").get(-1)
        truth = self._ground_truth()
        heartbeat_age = self._heartbeat_age(-1, now)
        if truth is None and timing is None and heartbeat_age is None:
            return None
        status = PlantStatus(heartbeat_age=heartbeat_age)
        if truth is not None:
            newest, message = truth
            status.flight_time = float(message["flight_time"])
            status.flight_state = self.flight_state_names.get(
                int(message["flight_state"]), str(message["flight_state"])
            )
            status.vehicle_count = int(message["vehicle_count"])
            status.ground_truth_age = now - newest.time
            status.smallest_separation = smallest_separation(message["position"][: max(0, status.vehicle_count)])
        if timing is not None:
            status.loops = loop_health(timing[1])
        return status


def smallest_separation(positions: Sequence[Sequence[float]]) -> Optional[float]:
    """The smallest distance between two of the positions (None for fewer than two)."""
    if len(positions) < 2:
        return None
    import numpy as np

    from pigeonlcm.analysis.metrics import minimum_pair_distances

    return float(minimum_pair_distances(np.asarray([positions], dtype=float))[0])
