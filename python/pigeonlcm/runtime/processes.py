"""The processes of a distributed run: finding the C++ executables (pigeon-plant-node,
pigeon-vehicle-node, pigeon-logger, the stall witness) and the children the launcher starts,
watches and stops."""

from __future__ import annotations

import ctypes
import importlib.resources
import os
import signal
import subprocess
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence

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
    raise LaunchError(
        f"the runtime's executables were not found: {'; '.join(missing) or 'no directory to look in'} "
        f"(build them, or set {BIN_DIR_VARIABLE} to the directory that holds them)"
    )


def find_executable(role: str, directories: Optional[Sequence[str]] = None) -> str:
    return find_executables(directories)[role]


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
    name: str  # "plant", "vehicle 3", "logger"
    role: str
    argv: List[str]
    output_path: str
    vehicle: Optional[int] = None
    host: Optional[int] = None  # with --hosts: the host namespace it runs in (host_network.py)
    process: Optional[subprocess.Popen] = None
    returncode: Optional[int] = None
    died_during_flight: bool = False
    exit_noticed: bool = False  # the launcher has looked at how it ended (poll() alone may reap it anywhere)
    stopped_by: str = ""  # "", "command", "SIGTERM", "SIGKILL"
    cpu_seconds: Optional[float] = None  # user + system time, once it has ended
    heartbeat_lost_at: Optional[float] = None  # flight time its heartbeat was found missing while it ran

    @property
    def pid(self) -> Optional[int]:
        return self.process.pid if self.process is not None else None

    def start(self, environment: Optional[Dict[str, str]] = None) -> None:
        output = open(self.output_path, "wb")
        try:
            self.process = subprocess.Popen(
                self.argv,
                stdin=subprocess.DEVNULL,
                stdout=output,
                stderr=subprocess.STDOUT,
                start_new_session=True,
                preexec_fn=_child_setup,
                env=environment,
            )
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
        return {
            "name": self.name,
            "role": self.role,
            "vehicle": self.vehicle,
            "host": self.host,
            "pid": self.pid,
            "exit_status": self.returncode,
            "exit": describe_exit(self.returncode) if self.returncode is not None else "running",
            "died_during_flight": self.died_during_flight,
            "stopped_by": self.stopped_by,
            "cpu_seconds": self.cpu_seconds,
            "heartbeat_lost_at": self.heartbeat_lost_at,
            "output": os.path.basename(self.output_path),
        }
