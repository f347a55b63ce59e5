"""The keys of one distributed flight (docs/security.md): a fresh swarm key and ground-station key
pair per flight by default, or the keys of a `pigeon-swarm keygen` directory (--key-dir), loaded by
the launcher with the station's secret key; the vehicles and the plant get a private directory that
holds only what they need (swarm.key, station.pub), whose path, not content, is on their command
lines. With authentication off (--no-auth) there are no keys and the processes get --no-auth.
The bytes of the keys never reach Python: they stay in the core's AuthenticationKeys."""

from __future__ import annotations

import os
import shutil
import tempfile
from typing import Any, Dict, List, Optional

UNAUTHENTICATED_WARNING = (
    "authentication OFF (--no-auth): any host on the group can move, land or stop the swarm (docs/security.md)"
)


class FlightKeys:
    def __init__(self, key_directory: Optional[str] = None, authenticate: bool = True) -> None:
        self.enabled = authenticate
        self.source = "none" if not authenticate else ("key directory" if key_directory else "fresh per flight")
        self.key_directory = key_directory
        self.station_keys: Any = None
        self._private: Optional[str] = None
        if not authenticate:
            return
        from pigeonlcm import _core

        self._private = tempfile.mkdtemp(prefix="pigeon-flight-keys-")  # 0700
        try:
            if key_directory is None:
                key_directory = os.path.join(self._private, "station")
                _core.write_new_authentication_keys(key_directory)
            self.station_keys = _core.load_authentication_keys(key_directory, True)
            _core.write_vehicle_key_set(self.station_keys, self.process_key_directory)
        except BaseException:
            self.cleanup()
            raise

    @property
    def process_key_directory(self) -> str:
        assert self._private is not None
        return os.path.join(self._private, "processes")

    def process_arguments(self) -> List[str]:
        """What the plant and every vehicle are started with."""
        return ["--key-dir", self.process_key_directory] if self.enabled else ["--no-auth"]

    def describe(self) -> Dict[str, Any]:
        """For summary.json: whether and how the flight was authenticated (no key material)."""
        description: Dict[str, Any] = {"enabled": self.enabled, "keys": self.source}
        if self.key_directory and self.source == "key directory":
            description["key_directory"] = os.path.abspath(self.key_directory)
        if not self.enabled:
            description["warning"] = UNAUTHENTICATED_WARNING
        return description

    def cleanup(self) -> None:
        """Removes the private directory (the fresh keys of this flight die with it)."""
        if self._private is not None:
            shutil.rmtree(self._private, ignore_errors=True)
            self._private = None
