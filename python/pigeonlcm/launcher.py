"""The supervisor of a distributed run: starts the logger, the plant and one process per vehicle
(the C++ executables of cpp/apps), sends COMMAND "start" once every process has sent a heartbeat,
shows progress on stderr (flight time, smallest separation from GROUND_TRUTH, loop health from
LOOP_TIMING_<I>), and ends on the scenario's end (the plant's COMMAND "stop"), on Ctrl-C or SIGTERM:
it then stops every child (COMMAND "stop", then SIGTERM, then SIGKILL), the logger last so that the
log is closed cleanly, and writes DIR/summary.json (summary.py).

A child that dies during the flight is reported at once with its exit status; the other vehicles
keep flying (the plant sends the dead vehicle's motors to a safe descent) and the launcher exits
non-zero. If the plant dies nothing can fly on, so the run ends there.

The launcher reads LCM in Python; no vehicle loop does. Contract of the processes and the messages:
docs/launch.md."""

from __future__ import annotations

import ctypes
import importlib.resources
import math
import os
import select
import shutil
import signal
import subprocess
import sys
import time
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, TextIO

import numpy as np

from pigeonlcm.machine_stalls import STALL_THRESHOLD_MS, WITNESS_FILE_NAME, describe_machine_stalls
from pigeonlcm.metrics import pairwise_distances
from pigeonlcm.runtime_config import CONFIG_FILE_NAME, write_runtime_config
from pigeonlcm.scenario import Scenario
from pigeonlcm.summary import (COMMAND_START, COMMAND_STOP, FAILSAFE_MODES, FLIGHT_WAITING, LAUNCHER_SENDER_ID,
                               LOG_FILE_NAME, MODE_FORMATION, Decoder, format_runtime_table, mode_names, summarise)

DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0"
# GROUND_TRUTH, HEARTBEAT, TELEMETRY_<I>, LOOP_TIMING_*: read by the launcher, logger and spy, by no
# vehicle, so kept off the group that every vehicle joins (and wakes for).
DEFAULT_MONITOR_URL = "udpm://239.255.76.67:7668?ttl=0"
DEFAULT_VEHICLE_URL_TEMPLATE = "udpm://239.255.76.67:{port}?ttl=0"
VEHICLE_PORT_BASE = 7700
BIN_DIR_VARIABLE = "PIGEONLCM_BIN_DIR"
EXECUTABLES = {"plant": "pigeon-plant-node", "vehicle": "pigeon-vehicle-node", "logger": "pigeon-logger"}
# Beside them, run with --realtime when present: it measures the machine's own stalls.
WITNESS_EXECUTABLE = "pigeon-stall-witness"
# Children that watch the flight rather than fly it: started first, no heartbeat, stopped last.
OBSERVER_ROLES = ("logger", "witness")

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_INTERRUPTED = 130


class LaunchError(RuntimeError):
    """The run could not be started (an executable is missing, a process sent no heartbeat)."""


# -------------------------------------------------------------------------------------------------
# Finding the executables


def executable_directories() -> List[str]:
    """Where the runtime's executables are looked for: $PIGEONLCM_BIN_DIR alone when it is set;
    else the installed package's pigeonlcm/bin, then the development build that the imported _core
    comes from (BUILD/cpp/apps)."""
    override = os.environ.get(BIN_DIR_VARIABLE)
    if override:
        return [override]
    directories = []
    try:
        directories.append(str(importlib.resources.files("pigeonlcm") / "bin"))
    except (ModuleNotFoundError, TypeError):
        pass
    try:
        from pigeonlcm import _core

        build = os.path.dirname(os.path.dirname(os.path.realpath(_core.__file__)))
        directories.append(os.path.join(build, "cpp", "apps"))
    except ImportError:
        pass
    return directories


def find_executables(directories: Optional[Sequence[str]] = None) -> Dict[str, str]:
    """role -> path of the three executables, all from the first directory that holds all three
    (never a mix of two builds)."""
    searched = list(directories) if directories is not None else executable_directories()
    for directory in searched:
        paths = {role: os.path.join(directory, name) for role, name in EXECUTABLES.items()}
        if all(os.path.isfile(path) and os.access(path, os.X_OK) for path in paths.values()):
            return paths
    missing = []
    for directory in searched:
        absent = [name for name in EXECUTABLES.values() if not os.access(os.path.join(directory, name), os.X_OK)]
        missing.append(f"{directory} lacks {', '.join(absent)}")
    raise LaunchError(f"the runtime's executables were not found: {'; '.join(missing) or 'no directory to look in'} "
                      f"(build them, or set {BIN_DIR_VARIABLE} to the directory that holds them)")


def find_executable(role: str, directories: Optional[Sequence[str]] = None) -> str:
    return find_executables(directories)[role]


def vehicle_url(template: str, vehicle: int) -> str:
    return template.format(port=VEHICLE_PORT_BASE + vehicle, id=vehicle)


# -------------------------------------------------------------------------------------------------
# Children


_PR_SET_PDEATHSIG = 1
try:
    _LIBC = ctypes.CDLL(None, use_errno=True)
except OSError:  # pragma: no cover - not Linux
    _LIBC = None


def _child_setup() -> None:
    """In the child before exec: end with the launcher (SIGTERM when it dies, even by SIGKILL)."""
    if _LIBC is not None:
        _LIBC.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)


def describe_exit(returncode: int) -> str:
    if returncode < 0:
        try:
            name = signal.Signals(-returncode).name
        except ValueError:
            name = f"signal {-returncode}"
        return f"killed by {name}"
    return f"exited with status {returncode}"


@dataclass
class Child:
    name: str                       # "plant", "vehicle 3", "logger"
    role: str
    argv: List[str]
    output_path: str
    vehicle: Optional[int] = None
    process: Optional[subprocess.Popen] = None
    returncode: Optional[int] = None
    died_during_flight: bool = False
    stopped_by: str = ""            # "", "command", "SIGTERM", "SIGKILL"
    cpu_seconds: Optional[float] = None  # user + system time, once it has ended

    @property
    def pid(self) -> Optional[int]:
        return self.process.pid if self.process is not None else None

    def start(self, environment: Optional[Dict[str, str]] = None) -> None:
        output = open(self.output_path, "wb")
        try:
            self.process = subprocess.Popen(self.argv, stdin=subprocess.DEVNULL, stdout=output,
                                            stderr=subprocess.STDOUT, start_new_session=True,
                                            preexec_fn=_child_setup, env=environment)
        finally:
            output.close()

    def poll(self) -> Optional[int]:
        """The exit status once it has ended (reaped here with wait4, which also gives its CPU time)."""
        if self.process is None or self.returncode is not None:
            return self.returncode
        try:
            pid, status, usage = os.wait4(self.process.pid, os.WNOHANG)
        except ChildProcessError:  # reaped elsewhere
            self.returncode = self.process.poll()
            return self.returncode
        if pid == 0:
            return None
        self.returncode = self.process.returncode = os.waitstatus_to_exitcode(status)
        self.cpu_seconds = usage.ru_utime + usage.ru_stime
        return self.returncode

    def signal(self, number: int) -> None:
        if self.process is not None and self.poll() is None:
            try:
                os.kill(self.process.pid, number)  # not Popen's, which would reap it before wait4 does
            except ProcessLookupError:
                pass

    def output_tail(self, lines: int = 5) -> str:
        try:
            with open(self.output_path, "rb") as stream:
                stream.seek(0, os.SEEK_END)
                stream.seek(max(stream.tell() - 4096, 0))
                text = stream.read().decode("utf-8", "replace")
        except OSError:
            return ""
        return "\n".join(text.rstrip().splitlines()[-lines:])

    def record(self) -> Dict[str, Any]:
        return {"name": self.name, "role": self.role, "vehicle": self.vehicle, "pid": self.pid,
                "exit_status": self.returncode,
                "exit": describe_exit(self.returncode) if self.returncode is not None else "running",
                "died_during_flight": self.died_during_flight, "stopped_by": self.stopped_by,
                "cpu_seconds": self.cpu_seconds,
                "output": os.path.basename(self.output_path)}


# -------------------------------------------------------------------------------------------------
# Live view of the shared channels


@dataclass
class LiveState:
    flight_time: Optional[float] = None
    separation: Optional[float] = None          # m, now
    smallest_separation: Optional[float] = None  # m, since the start
    stop_seen: bool = False
    heartbeats: Dict[int, float] = field(default_factory=dict)  # sender's process id -> monotonic time
    modes: Dict[int, int] = field(default_factory=dict)  # a vehicle's process id -> its heartbeat's MODE_*
    failsafe_seen: Dict[int, float] = field(default_factory=dict)  # process id -> flight time of its first failsafe
    loop_timing: Dict[int, Any] = field(default_factory=dict)

    def loop_health(self) -> str:
        """The vehicles' loops at a glance: worst wake-up p99 and total overruns of each loop."""
        worst: Dict[str, float] = {}
        overruns: Dict[str, int] = defaultdict(int)
        periods: Dict[str, int] = defaultdict(int)
        for sender, message in self.loop_timing.items():
            if sender < 0:
                continue
            for statistics in message.loops[:int(message.loop_count)]:
                name = str(statistics.name)
                worst[name] = max(worst.get(name, 0.0), float(statistics.wake_latency_p99_us))
                overruns[name] += int(statistics.overruns)
                periods[name] += int(statistics.periods)
        if not worst:
            return "loops: -"
        return "loops wake p99, overruns: " + ", ".join(
            f"{name} {worst[name] / 1000.0:.2f} ms {overruns[name]}/{periods[name]}" for name in worst)


class SharedBus:
    """The launcher's LCM: COMMAND on the shared URL (it publishes commands and hears the plant's
    stop), GROUND_TRUTH, LOOP_TIMING_<I> and HEARTBEAT on the monitor URL, decoded into a LiveState."""

    def __init__(self, url: str, vehicle_count: int, monitor_url: Optional[str] = None) -> None:
        import lcm

        self.lcm = lcm.LCM(url)
        self.monitor = self.lcm if monitor_url in (None, url) else lcm.LCM(monitor_url)
        self.vehicle_count = vehicle_count
        self.state = LiveState()
        self.decoder = Decoder()
        self.sequence = 0
        self._next_truth = 0.0
        self.lcm.subscribe("COMMAND", self._on_message)
        for channel in ("GROUND_TRUTH", "LOOP_TIMING_.*", "HEARTBEAT"):
            self.monitor.subscribe(channel, self._on_message)
        self._instances = {instance.fileno(): instance for instance in (self.lcm, self.monitor)}

    def _on_message(self, channel: str, data: bytes) -> None:
        if channel == "GROUND_TRUTH":
            now = time.monotonic()
            if now < self._next_truth:  # 10 Hz is plenty for the progress line; the summary has every sample
                return
            self._next_truth = now + 0.1
        message = self.decoder.decode(data)
        if message is None:
            return
        kind = type(message).__name__
        state = self.state
        if kind == "ground_truth_t":
            count = min(int(message.vehicle_count), self.vehicle_count)
            if int(message.flight_state) != FLIGHT_WAITING:
                state.flight_time = float(message.flight_time)
            positions = np.asarray(message.position, dtype=float)[:count]
            if count >= 2 and np.isfinite(positions).all():
                state.separation = float(pairwise_distances(positions[None])[0].min())
                state.smallest_separation = (state.separation if state.smallest_separation is None
                                             else min(state.smallest_separation, state.separation))
        elif kind == "loop_timing_t":
            state.loop_timing[int(message.sender_id)] = message
        elif kind == "heartbeat_t":
            process_id = int(message.process_id)
            state.heartbeats[process_id] = time.monotonic()
            if str(message.process_name) == "pigeon-vehicle-node":
                mode = int(message.mode)
                state.modes[process_id] = mode
                if mode in FAILSAFE_MODES:
                    state.failsafe_seen.setdefault(process_id, float(message.flight_time))
        elif kind == "command_t" and int(message.command) == COMMAND_STOP \
                and int(message.sender_id) != LAUNCHER_SENDER_ID:
            state.stop_seen = True

    def handle(self, timeout_seconds: float) -> None:
        """Handles every message that arrives within timeout_seconds (at least one wait)."""
        deadline = time.monotonic() + max(timeout_seconds, 0.0)
        while True:
            remaining = deadline - time.monotonic()
            readable, _, _ = select.select(list(self._instances), [], [], max(remaining, 0.0))
            if not readable:
                return
            for descriptor in readable:
                self._instances[descriptor].handle()
            if time.monotonic() >= deadline:
                return

    def publish_command(self, code: int, target: int = -1) -> None:
        import pigeon_msgs

        message = pigeon_msgs.command_t()
        message.utime = int(time.time() * 1e6)
        message.sender_id = LAUNCHER_SENDER_ID
        message.sequence = self.sequence
        message.command = code
        message.target_id = target
        self.sequence += 1
        self.lcm.publish("COMMAND", message.encode())


# -------------------------------------------------------------------------------------------------
# The run


@dataclass
class LaunchOptions:
    lcm_url: str = DEFAULT_LCM_URL
    monitor_url: str = DEFAULT_MONITOR_URL
    vehicle_url_template: str = DEFAULT_VEHICLE_URL_TEMPLATE
    realtime: bool = False
    seed: Optional[int] = None
    bin_directories: Optional[List[str]] = None
    start_timeout: Optional[float] = None  # s for every process's first heartbeat (None: 20 + N / 2)
    end_slack: float = 30.0           # s past the scenario's duration before the launcher ends it itself
    stop_grace: float = 5.0           # s for a child to exit on COMMAND "stop", then again on SIGTERM
    progress_interval: float = 1.0    # s between progress lines (redrawn in place on a terminal)
    summary: bool = True
    plots: bool = True
    log_vehicle_urls: bool = True     # also log SENSORS_<I> and MOTORS_<I> (2 x 250 Hz per vehicle)
    vehicle_arguments: List[str] = field(default_factory=list)
    plant_arguments: List[str] = field(default_factory=list)


@dataclass
class LaunchResult:
    exit_code: int
    end_reason: str
    completed: bool
    children: List[Dict[str, Any]]
    summary: Optional[Dict[str, Any]]
    directory: str


class Launcher:
    def __init__(self, scenario: Scenario, directory: str, options: Optional[LaunchOptions] = None,
                 stream: Optional[TextIO] = None) -> None:
        self.scenario = scenario
        self.directory = directory
        self.options = options or LaunchOptions()
        self.stream = stream if stream is not None else sys.stderr
        self.interactive = bool(getattr(self.stream, "isatty", lambda: False)())
        self.children: List[Child] = []
        self.failures: List[str] = []
        self._signal_received: Optional[int] = None
        self._progress_line_length = 0

    # -- output ------------------------------------------------------------------------------
    def say(self, text: str) -> None:
        """A line that stays (an event), above the redrawn progress line on a terminal."""
        if self.interactive and self._progress_line_length:
            self.stream.write("\r" + " " * self._progress_line_length + "\r")
            self._progress_line_length = 0
        self.stream.write(f"pigeon-swarm launch: {text}\n")
        self.stream.flush()

    def _progress(self, state: LiveState) -> None:
        flight = "-" if state.flight_time is None else f"{max(state.flight_time, 0.0):5.1f}"
        now = "-" if state.separation is None else f"{state.separation:.2f}"
        smallest = "-" if state.smallest_separation is None else f"{state.smallest_separation:.2f}"
        line = (f"t {flight}/{self.scenario.duration_s:.0f} s | separation {now} m (min {smallest} m) | "
                f"vehicles {self._vehicle_health(state)} | {state.loop_health()}")
        if self.interactive:
            line = line[:max(shutil.get_terminal_size().columns - 1, 20)]  # a wrapped line cannot be redrawn
            padding = " " * max(self._progress_line_length - len(line), 0)
            self.stream.write("\r" + line + padding)
            self._progress_line_length = len(line)
        else:
            self.stream.write(line + "\n")
        self.stream.flush()

    def _vehicle_health(self, state: LiveState) -> str:
        """"3/4 nominal, 1 failsafe": vehicles flying normally by their last heartbeat's mode (before
        the start, waiting counts as normal), then the others by what they are doing."""
        others: Dict[str, int] = defaultdict(int)
        nominal = 0
        for child in self.children:
            if child.role != "vehicle":
                continue
            mode = state.modes.get(child.pid)
            if child.poll() is not None:
                others["down"] += 1
            elif mode in FAILSAFE_MODES:
                others["failsafe"] += 1
            elif mode == MODE_FORMATION or mode is None or (mode == 0 and state.flight_time is None):
                nominal += 1
            else:
                others[mode_names().get(mode, f"mode {mode}")] += 1
        return f"{nominal}/{self.scenario.vehicle_count} nominal" + "".join(
            f", {count} {name}" for name, count in sorted(others.items()))

    def _report_vehicle_health(self, summary: Optional[Dict[str, Any]]) -> None:
        """Every vehicle that did not fly the whole flight normally, as a failure of the run: from the
        summary (failsafe episodes, final mode, on the ground) or, without one, the heartbeats."""
        if summary is not None:
            reasons = summary.get("not_nominal") or {}
            for vehicle, why in sorted(reasons.items(), key=lambda item: int(item[0])):
                if why == ["process died"]:
                    continue  # already reported when it died
                self.failures.append(f"vehicle {vehicle} not nominal: {'; '.join(why)}")
                self.say(self.failures[-1])
            failsafe = summary.get("failsafe_vehicles") or []
        else:
            state = self._bus.state
            failsafe = [child.vehicle for child in self.children
                        if child.role == "vehicle" and child.pid in state.failsafe_seen]
            for child in self.children:
                if child.role == "vehicle" and child.pid in state.failsafe_seen:
                    self.failures.append(f"vehicle {child.vehicle} entered the failsafe at "
                                         f"t = {state.failsafe_seen[child.pid]:.1f} s")
                    self.say(self.failures[-1])
        if failsafe:
            self.say(f"vehicles in failsafe: {', '.join(str(vehicle) for vehicle in failsafe)} of "
                     f"{self.scenario.vehicle_count}: the flight is no success")

    # -- signals -----------------------------------------------------------------------------
    def _on_signal(self, number: int, _frame: Any) -> None:
        if self._signal_received is not None:  # a second one: no more patience
            for child in self.children:
                child.signal(signal.SIGKILL)
        self._signal_received = number

    # -- children ----------------------------------------------------------------------------
    def _plan(self, config_path: str, log_path: str) -> None:
        options = self.options
        executables = find_executables(options.bin_directories)
        logs = os.path.join(self.directory, "processes")
        shared = options.lcm_url
        template = options.vehicle_url_template
        count = self.scenario.vehicle_count
        common = ["--config", config_path, "--lcm-url", shared, "--monitor-url", options.monitor_url,
                  "--vehicle-url-template", template]
        realtime = ["--realtime"] if options.realtime else []
        urls = [shared] + ([options.monitor_url] if options.monitor_url != shared else [])
        if options.log_vehicle_urls:
            urls += [vehicle_url(template, vehicle) for vehicle in range(count)]
        logger = [executables["logger"], "--output", log_path]
        for url in urls:
            logger += ["--url", url]
        self.children.append(Child("logger", "logger", logger, os.path.join(logs, "logger.log")))
        witness = os.path.join(os.path.dirname(executables["plant"]), WITNESS_EXECUTABLE)
        if options.realtime and os.access(witness, os.X_OK):
            self.children.append(Child("stall witness", "witness",
                                       [witness, "--output", os.path.join(self.directory, WITNESS_FILE_NAME),
                                        "--sched-deadline", "--sched-fifo", "99", "--mlockall", "--threshold-ms",
                                        str(STALL_THRESHOLD_MS)],
                                       os.path.join(logs, "stall-witness.log")))
        self.children.append(Child("plant", "plant", [executables["plant"], *common, *realtime,
                                                      *options.plant_arguments],
                                   os.path.join(logs, "plant.log")))
        vehicle_executable = executables["vehicle"]
        for vehicle in range(count):
            self.children.append(Child(f"vehicle {vehicle}", "vehicle",
                                       [vehicle_executable, "--id", str(vehicle), *common, *realtime,
                                        *options.vehicle_arguments],
                                       os.path.join(logs, f"vehicle-{vehicle}.log"), vehicle=vehicle))

    def _check_children(self) -> bool:
        """Reports children that died since the last check; False when the plant is gone."""
        plant_alive = True
        state = self._bus.state
        for child in self.children:
            if child.returncode is not None or state.stop_seen:
                continue
            if child.poll() is None:
                continue
            noticed_at = state.flight_time
            if child.returncode == 0 and child.role in ("plant", "vehicle") and self._stop_arrives(0.5):
                continue  # it heard the plant's COMMAND "stop" at the scenario's end before we did
            if child.role == "plant" and child.returncode == 0 and state.flight_time is not None \
                    and state.flight_time >= self.scenario.duration_s - 0.1:
                return False  # it reached the end and exited (its COMMAND "stop" is still on the way)
            child.died_during_flight = True
            when = f" at t = {noticed_at:.1f} s" if noticed_at is not None else ""
            message = f"{child.name} (pid {child.pid}) {describe_exit(child.returncode)}{when}"
            tail = child.output_tail()
            self.failures.append(message)
            self.say(message + ("; its last output:\n    " + tail.replace("\n", "\n    ") if tail else ""))
            if child.role == "vehicle":
                self.say("the other vehicles fly on; the plant sends this one's motors to a safe descent")
            if child.role == "plant":
                plant_alive = False
        return plant_alive

    def _stop_arrives(self, seconds: float) -> bool:
        """Whether a COMMAND "stop" from another process is heard within seconds."""
        deadline = time.monotonic() + seconds
        while not self._bus.state.stop_seen and time.monotonic() < deadline:
            self._bus.handle(0.05)
        return self._bus.state.stop_seen

    def _stop_children(self, command_already_sent: bool) -> None:
        """Vehicles and plant first (COMMAND "stop", then SIGTERM, then SIGKILL), the logger last."""
        flyers = [child for child in self.children if child.role not in OBSERVER_ROLES]
        if not command_already_sent:
            self._bus.publish_command(COMMAND_STOP)
        for child in flyers:
            if child.poll() is None:
                child.stopped_by = "command"
        self._wait_for(flyers, self.options.stop_grace)
        for number, label in ((signal.SIGTERM, "SIGTERM"), (signal.SIGKILL, "SIGKILL")):
            remaining = [child for child in flyers if child.poll() is None]
            if not remaining:
                break
            for child in remaining:
                child.stopped_by = label
                child.signal(number)
            self._wait_for(remaining, self.options.stop_grace)
        for child in self.children:
            if child.role in OBSERVER_ROLES and child.poll() is None:
                time.sleep(0.2)  # the last messages in flight reach the log
                child.stopped_by = "SIGTERM"
                child.signal(signal.SIGTERM)
                self._wait_for([child], self.options.stop_grace)
                if child.poll() is None:
                    child.stopped_by = "SIGKILL"
                    child.signal(signal.SIGKILL)
                    self._wait_for([child], self.options.stop_grace)

    def _wait_for(self, children: List[Child], seconds: float) -> None:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline and any(child.poll() is None for child in children):
            self._bus.handle(0.05)

    def _report_stop_statuses(self) -> None:
        for child in self.children:
            if child.died_during_flight or child.returncode is None:
                continue
            cleanly = child.returncode == 0 or (child.role == "logger" and child.returncode == -signal.SIGTERM)
            if child.stopped_by == "SIGKILL" or not cleanly:
                message = f"{child.name} (pid {child.pid}) {describe_exit(child.returncode)} when stopped"
                if child.stopped_by in ("SIGTERM", "SIGKILL"):
                    message += f" (it did not exit on COMMAND \"stop\"; sent {child.stopped_by})"
                self.failures.append(message)
                self.say(message)

    # -- main ------------------------------------------------------------------------------
    def run(self) -> LaunchResult:
        config_path = os.path.join(self.directory, CONFIG_FILE_NAME)
        log_path = os.path.join(self.directory, LOG_FILE_NAME)
        self._plan(config_path, log_path)  # finds the executables before anything is written
        try:
            self._bus = SharedBus(self.options.lcm_url, self.scenario.vehicle_count, self.options.monitor_url)
        except RuntimeError as error:  # LCM has printed why on stderr (usually: no multicast route)
            raise LaunchError(f"--lcm-url {self.options.lcm_url} / --monitor-url {self.options.monitor_url}: "
                              f"LCM cannot open it ({error}); UDP multicast "
                              "needs a route, e.g. `sudo ip route add 224.0.0.0/4 dev lo` for this host only "
                              "(docs/launch.md)") from None
        os.makedirs(os.path.join(self.directory, "processes"), exist_ok=True)
        write_runtime_config(self.scenario, config_path, self.options.seed)
        self._write_scenario()

        previous = {}
        in_main_thread = _in_main_thread()
        if in_main_thread:
            for number in (signal.SIGINT, signal.SIGTERM):
                previous[number] = signal.signal(number, self._on_signal)
        end_reason, completed = "", False
        try:
            for child in self.children:
                child.start()
            self.say(f"{self.scenario.name}: {self.scenario.vehicle_count} vehicles, "
                     f"{self.scenario.duration_s:g} s; log {log_path}; process output in "
                     f"{os.path.join(self.directory, 'processes')}")
            end_reason, completed = self._fly()
        finally:
            self._stop_children(command_already_sent=self._bus.state.stop_seen)
            if in_main_thread:
                for number, handler in previous.items():
                    signal.signal(number, handler)
        self._report_stop_statuses()
        self.say(f"ended: {end_reason}")

        summary = None
        if self.options.summary:
            summary = self._summarise(log_path, end_reason, completed)
        self._report_vehicle_health(summary)
        if self._signal_received is not None:
            code = EXIT_INTERRUPTED if self._signal_received == signal.SIGINT else 128 + self._signal_received
        else:
            code = EXIT_FAILURE if self.failures or not completed else EXIT_OK
        return LaunchResult(exit_code=code, end_reason=end_reason, completed=completed,
                            children=[child.record() for child in self.children], summary=summary,
                            directory=self.directory)

    def _write_scenario(self) -> None:
        import yaml

        data = self.scenario.to_dict()
        if self.options.seed is not None:
            data["seed"] = self.options.seed
        with open(os.path.join(self.directory, "scenario.yaml"), "w", encoding="utf-8") as stream:
            yaml.safe_dump(data, stream, sort_keys=False, default_flow_style=None)

    def _fly(self) -> "tuple[str, bool]":
        """Returns (why the flight ended, whether it reached the scenario's end)."""
        options = self.options
        state = self._bus.state
        # Heartbeats count by process id: a process of another run on this network is not ours.
        expected = {child.pid: child.name for child in self.children if child.role not in OBSERVER_ROLES}
        start_timeout = options.start_timeout
        if start_timeout is None:
            start_timeout = 20.0 + 0.5 * self.scenario.vehicle_count
        deadline = time.monotonic() + start_timeout
        while not set(expected) <= set(state.heartbeats):
            if self._signal_received is not None:
                return f"interrupted ({signal.Signals(self._signal_received).name}) before the start", False
            if not self._check_children() or any(child.returncode is not None for child in self.children):
                self.failures.append("a process ended before the start")
                return "a process ended before the start", False
            if time.monotonic() > deadline:
                missing = ", ".join(name for pid, name in expected.items() if pid not in state.heartbeats)
                self.failures.append(f"no heartbeat from {missing} within {start_timeout:g} s")
                self.say(self.failures[-1])
                return "not every process started", False
            self._bus.handle(0.1)

        self.say("every process is up: start")
        self._bus.publish_command(COMMAND_START)
        started = time.monotonic()
        last_start_sent = started
        end_by = started + self.scenario.duration_s + options.end_slack
        next_progress = started + options.progress_interval
        while True:
            self._bus.handle(0.05)
            now = time.monotonic()
            if state.flight_time is None and now - last_start_sent > 1.0:
                self._bus.publish_command(COMMAND_START)  # the first one may have beaten a subscription
                last_start_sent = now
            plant_alive = self._check_children()
            if state.stop_seen:
                return "the scenario's end (COMMAND \"stop\" from the plant)", True
            if not plant_alive:
                plant = next(child for child in self.children if child.role == "plant")
                if not plant.died_during_flight:
                    return "the scenario's end (the plant exited)", True
                return "the plant ended", False
            if self._signal_received is not None:
                return f"interrupted ({signal.Signals(self._signal_received).name})", False
            if now > end_by:
                self.failures.append(f"no COMMAND \"stop\" from the plant {options.end_slack:g} s after the "
                                     "scenario's end")
                self.say(self.failures[-1])
                return "timed out waiting for the scenario's end", False
            if now >= next_progress:
                self._progress(state)
                next_progress += options.progress_interval

    def _summarise(self, log_path: str, end_reason: str, completed: bool) -> Optional[Dict[str, Any]]:
        if self.interactive and self._progress_line_length:
            self.stream.write("\n")
            self._progress_line_length = 0
        if not os.path.exists(log_path):
            self.failures.append(f"no log at {log_path}")
            self.say(self.failures[-1])
            return None
        try:
            summary = summarise(log_path, self.scenario, self.directory, self.options.seed,
                                processes=[child.record() for child in self.children], completed=completed,
                                end_reason=end_reason, plots=self.options.plots,
                                vehicle_urls_logged=self.options.log_vehicle_urls)
        except Exception as error:  # noqa: BLE001 - the run happened; say why its summary did not
            self.failures.append(f"summary: {type(error).__name__}: {error}")
            self.say(self.failures[-1])
            return None
        missing = summary.get("missing_channels") or []
        if missing and completed:
            self.say(f"channels missing from the log: {', '.join(missing)}")
        return summary


def _in_main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def launch(scenario: Scenario, directory: str, options: Optional[LaunchOptions] = None,
           stream: Optional[TextIO] = None) -> LaunchResult:
    """Flies scenario with the distributed runtime; see Launcher."""
    return Launcher(scenario, directory, options, stream).run()


def print_summary(summary: Dict[str, Any], stream: TextIO) -> None:
    from pigeonlcm.metrics import format_metrics_table

    if summary.get("metrics"):
        stream.write(format_metrics_table(summary["metrics"]) + "\n")
    stream.write(format_runtime_table(summary) + "\n")
    latency = summary.get("neighbour_state_latency_ms") or {}
    if latency.get("p50") is not None:
        stream.write(f"NEIGHBOUR_STATE age on arrival at the logger p50 {latency['p50']:.3f} ms, "
                     f"p99 {latency['p99']:.3f} ms\n")
    lost = {name: data["lost"] for name, data in summary.get("channels", {}).items() if data.get("lost")}
    stream.write("messages lost: " + (", ".join(f"{name} {count}" for name, count in lost.items()) or "none") + "\n")
    stream.write(describe_machine_stalls(summary.get("machine_stalls")) + "\n")
