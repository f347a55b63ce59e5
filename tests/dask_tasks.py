"""What the Dask executor tests run on the workers: run_one, with each start and end of a task
recorded as a file (task index, worker pid) in a directory, and a worker that kills itself the first
time it starts a chosen task."""

from __future__ import annotations

import os
import signal
import time
import uuid

from pigeonlcm.experiments.tasks import run_one


def recording_run_one(directory, victim, task):
    data, seed, keep = task
    index = data["__index__"]
    name = f"{index}-{os.getpid()}-{uuid.uuid4().hex}"
    open(os.path.join(directory, name + ".start"), "w").close()
    if index == victim and not os.path.exists(os.path.join(directory, "killed")):
        open(os.path.join(directory, "killed"), "w").close()
        # Mid-task: a second in, by when the client has fetched what the worker finished before
        # (a result finished in the instant before a worker dies, not yet fetched, dies with it).
        time.sleep(1.0)
        os.kill(os.getpid(), signal.SIGKILL)
    clean = {key: value for key, value in data.items() if key != "__index__"}
    result = run_one((clean, seed, keep))
    open(os.path.join(directory, name + ".end"), "w").close()
    return result


def executions(directory, suffix):
    """{task index: [worker pids]} of the records with suffix (.start or .end)."""
    found = {}
    for name in os.listdir(directory):
        if name.endswith(suffix):
            index, pid, _ = name[: -len(suffix)].split("-")
            found.setdefault(int(index), []).append(int(pid))
    return found
