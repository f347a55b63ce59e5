"""Flying many (scenario, seed) tasks, in worker processes when asked, for the experiment runner
and the sweep alike; and deep_merge, how both lay overrides over a scenario's mapping."""

from __future__ import annotations

import copy
import multiprocessing
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple


def deep_merge(data: Dict[str, Any], overrides: Mapping[str, Any]) -> Dict[str, Any]:
    """data (changed in place) with overrides merged in: mappings merge key by key, anything else
    replaces."""
    for key, value in overrides.items():
        if isinstance(value, Mapping) and isinstance(data.get(key), dict):
            deep_merge(data[key], value)
        else:
            data[key] = copy.deepcopy(value)
    return data


# -------------------------------------------------------------------------------------------------
# Running


def run_one(task: Tuple[Dict[str, Any], int, bool]) -> Tuple[Dict[str, Any], Any]:
    """(metrics with the comparison metrics, the SimulationResult when asked for) of one scenario
    mapping flown with one seed. Top level so that worker processes can import it."""
    from pigeonlcm.experiments.run_metrics import run_metrics
    from pigeonlcm.sim.lockstep import simulate

    data, seed, keep = task
    result = simulate(data, seed=seed)
    return run_metrics(result), (result if keep else None)


def run_tasks(
    tasks: Sequence[Tuple[Dict[str, Any], int, bool]],
    jobs: int = 1,
    on_done: Optional[Callable[[int, Dict[str, Any]], None]] = None,
    worker: Callable[[Any], Tuple[Dict[str, Any], Any]] = run_one,
) -> List[Tuple[Dict[str, Any], Any]]:
    """Runs worker (run_one unless given: a top-level function, for the worker processes) on every
    task, in order when jobs is 1, else in a pool of `jobs` processes; on_done(index, metrics)
    after each. The results come back in the order of the tasks."""
    results: List[Any] = [None] * len(tasks)
    if jobs <= 1 or len(tasks) <= 1:
        for index, task in enumerate(tasks):
            results[index] = worker(task)
            if on_done is not None:
                on_done(index, results[index][0])
        return results
    # fork where there is one: a script calling sweep() then needs no `if __name__ == "__main__"`
    # guard (spawn re-runs the main module in every worker), and workers start in milliseconds.
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    with ProcessPoolExecutor(max_workers=min(jobs, len(tasks)), mp_context=context) as pool:
        futures = {pool.submit(worker, task): index for index, task in enumerate(tasks)}
        try:
            for future in as_completed(futures):
                index = futures[future]
                results[index] = future.result()
                if on_done is not None:
                    on_done(index, results[index][0])
        except BaseException:
            for future in futures:
                future.cancel()
            raise
    return results
