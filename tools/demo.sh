#!/usr/bin/env bash
# The README's main job: the paper's four-vehicle square flown by the distributed runtime
# (one process per vehicle, a plant process, LCM multicast), inside a private network namespace so
# that no packet, not even an IGMP report, leaves this machine's loopback. Creating the namespace
# needs root, so the flight runs as root, with --realtime (SCHED_FIFO, locked memory) since root may;
# the outputs are then handed back to the calling user.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/launch-four-square}
launch=(.venv/bin/python -m pigeonlcm.runtime.netns .venv/bin/pigeon-swarm launch --vehicles 4 --realtime --out "$out")
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
status=0
"${as_root[@]}" "${launch[@]}" || status=$?
if [ -d "$out" ] && [ "$(id -u)" -ne 0 ]; then
  sudo chown -R "$(id -u):$(id -g)" "$out"
fi
exit "$status"
