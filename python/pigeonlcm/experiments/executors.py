"""Where the runs of a sweep or an experiment fly: here (in order, or in a pool of worker
processes) or on a Dask cluster through a concurrent.futures executor over dask.distributed. A Dask run
gets the same tasks and returns the same results in the same order; with no scheduler address it
starts a LocalCluster of worker processes bound to 127.0.0.1 (no dashboard), so nothing listens
beyond this machine. A worker that dies costs the task it was running: the scheduler flies that
task again on another worker (up to distributed's allowed-failures, 3), and results already
collected are not lost because the client fetches each as soon as it is done and releases it on
the cluster (a result finished in the instant before the worker died, not yet fetched, is flown
again too)."""

from __future__ import annotations

import contextlib
import multiprocessing
import re
import threading
from concurrent.futures import CancelledError, Executor, Future, ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any, Iterator, Optional, Set

EXECUTORS = ("local", "dask")
SCHEDULER_ADDRESS = re.compile(r"tcp://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9.-]+):(\d{1,5})")
LOCAL_HOST = "127.0.0.1"


class ExecutorUnavailable(RuntimeError):
    """The executor asked for cannot be used here (a missing package, a scheduler not reached)."""


@dataclass(frozen=True)
class ExecutorChoice:
    kind: str = "local"  # local or dask
    jobs: int = 1  # local: worker processes; dask without a scheduler: LocalCluster workers
    scheduler: Optional[str] = None  # dask: tcp://HOST:PORT of a running scheduler

    def __post_init__(self) -> None:
        if self.kind not in EXECUTORS:
            raise ValueError(f"--executor: {self.kind!r}: expected one of {', '.join(EXECUTORS)}")
        if self.scheduler is not None:
            if self.kind != "dask":
                raise ValueError(f"--scheduler: {self.scheduler!r}: only with --executor dask")
            match = SCHEDULER_ADDRESS.fullmatch(self.scheduler)
            if match is None or not 0 < int(match.group(2)) < 65536:
                raise ValueError(f"--scheduler: {self.scheduler!r}: expected tcp://HOST:PORT")

    @property
    def sequential(self) -> bool:
        return self.kind == "local" and self.jobs <= 1

    def describe(self) -> str:
        if self.kind == "local":
            return f"{self.jobs} jobs"
        return f"dask {self.scheduler}" if self.scheduler else f"dask LocalCluster, {self.jobs} workers"


def require_distributed():
    try:
        import distributed
    except ImportError:
        raise ExecutorUnavailable(
            "--executor dask needs the Python package 'distributed', which is not installed "
            "(pip install 'pigeonlcm[dask]')"
        ) from None
    return distributed


@contextlib.contextmanager
def open_executor(choice: ExecutorChoice, task_count: int) -> Iterator[Executor]:
    """A concurrent.futures executor for choice, shut down (and its cluster closed) on exit."""
    if choice.kind == "local":
        # fork where there is one: a script calling sweep() then needs no `if __name__ == "__main__"`
        # guard (spawn re-runs the main module in every worker), and workers start in milliseconds.
        methods = multiprocessing.get_all_start_methods()
        context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
        with ProcessPoolExecutor(max_workers=max(1, min(choice.jobs, task_count)), mp_context=context) as pool:
            yield pool
        return
    distributed = require_distributed()
    with contextlib.ExitStack() as stack:
        if choice.scheduler is not None:
            try:
                client = stack.enter_context(distributed.Client(choice.scheduler, timeout="20s"))
            except (OSError, TimeoutError) as error:
                raise ExecutorUnavailable(f"--scheduler: {choice.scheduler!r}: cannot connect ({error})") from None
        else:
            cluster = stack.enter_context(local_cluster(choice.jobs))
            client = stack.enter_context(distributed.Client(cluster))
        executor = ReleasingDaskExecutor(client)
        try:
            yield executor
        finally:
            executor.shutdown(wait=False)


class ReleasingDaskExecutor(Executor):
    """concurrent.futures over a dask.distributed Client, like Client.get_executor(), except that
    each task's result is fetched as soon as it is done and its Dask future released at once: a
    result still referenced on the cluster is flown again when the worker holding it dies, and
    distributed's own executor keeps its futures referenced until they are collected."""

    def __init__(self, client) -> None:
        self._client = client
        self._pending: Set[Any] = set()
        self._lock = threading.Lock()

    def submit(self, fn, *args, **kwargs) -> Future:
        result: Future = Future()
        result.set_running_or_notify_cancel()
        task = self._client.submit(fn, *args, pure=False, **kwargs)
        with self._lock:
            self._pending.add(task)

        def collect(done) -> None:  # runs in distributed's callback thread
            try:
                if done.status == "finished":
                    result.set_result(done.result())
                elif done.status == "cancelled":
                    result.set_exception(CancelledError())
                else:
                    result.set_exception(done.exception())
            except BaseException as error:  # the fetch itself failed
                if not result.done():
                    result.set_exception(error)
            finally:
                with self._lock:
                    self._pending.discard(done)
                done.release()

        task.add_done_callback(collect)
        return result

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        with self._lock:
            pending = list(self._pending)
        if pending and (cancel_futures or not wait):
            self._client.cancel(pending)


def local_cluster(workers: int):
    """A LocalCluster of worker processes (one thread each) on 127.0.0.1 only, no dashboard."""
    distributed = require_distributed()
    return distributed.LocalCluster(
        n_workers=max(1, workers),
        threads_per_worker=1,
        processes=True,
        host=LOCAL_HOST,
        dashboard_address=None,
        silence_logs=40,  # logging.ERROR: a worker restarted after a crash is reported by the run
    )
