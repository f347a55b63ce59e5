"""Sweeps and experiments on Dask (`--executor dask`): the same grid flown on a LocalCluster of two
worker processes and locally gives equal results; a worker killed mid-sweep costs only the task it
was running, which is flown again on another worker; the cluster listens on 127.0.0.1 only; and
the options' errors name the option."""

from __future__ import annotations

import functools
import json
import os

import pytest
from distributed import Client

from dask_tasks import executions, recording_run_one
from pigeonlcm import Scenario
from pigeonlcm.cli import main
from pigeonlcm.experiments.executors import ExecutorChoice, local_cluster
from pigeonlcm.experiments.sweep import parse_grid, sweep
from pigeonlcm.experiments.tasks import run_tasks


@pytest.fixture(scope="module")
def cluster():
    with local_cluster(2) as created:
        yield created


def short_scenario(small_scenario_dict):
    small_scenario_dict["duration_s"] = 3.0
    return Scenario.from_dict(small_scenario_dict)


def plain(result) -> str:
    return json.dumps(result.to_dict(), sort_keys=True)


def test_a_dask_sweep_gives_the_local_sweeps_results(cluster, small_scenario_dict):
    scenario = short_scenario(small_scenario_dict)
    axes = [parse_grid("k_x_v=0.15:1.2:2"), parse_grid("R_o=1.5,2.5")]
    local = sweep(scenario, axes, [1, 2], jobs=1)
    on_dask = sweep(scenario, axes, [1, 2], executor=ExecutorChoice("dask", scheduler=cluster.scheduler_address))
    assert plain(on_dask) == plain(local)
    assert len({json.dumps(cell.runs, sort_keys=True) for cell in local.cells}) == 4  # the cells differ


def test_the_local_cluster_listens_on_localhost_only(cluster):
    assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
    with Client(cluster) as client:
        workers = client.scheduler_info()["workers"]
    assert len(workers) == 2
    assert all(address.startswith("tcp://127.0.0.1:") for address in workers)


def test_a_worker_killed_mid_sweep_costs_only_its_task(cluster, small_scenario_dict, tmp_path):
    scenario = short_scenario(small_scenario_dict)
    base = scenario.to_dict()
    tasks = []
    for index, k_x_v in enumerate((0.15, 0.4, 0.8, 1.2, 1.6, 2.0)):
        data = json.loads(json.dumps(base))
        data["gains"]["k_x_v"] = k_x_v
        tasks.append((dict(data, __index__=index), 1, False))
    victim = 3
    function = functools.partial(recording_run_one, str(tmp_path), victim)
    choice = ExecutorChoice("dask", scheduler=cluster.scheduler_address)
    with Client(cluster) as client:
        pids_before = set(client.run(os.getpid).values())
    results = run_tasks(tasks, executor=choice, function=function)
    local = run_tasks([({k: v for k, v in data.items() if k != "__index__"}, seed, keep) for data, seed, keep in tasks])
    assert json.dumps([metrics for metrics, _ in results], sort_keys=True) == json.dumps(
        [metrics for metrics, _ in local], sort_keys=True
    )
    assert os.path.exists(tmp_path / "killed")
    starts, ends = executions(tmp_path, ".start"), executions(tmp_path, ".end")
    assert {index: len(pids) for index, pids in ends.items()} == {index: 1 for index in range(len(tasks))}
    assert {index: len(pids) for index, pids in starts.items()} == {
        index: 2 if index == victim else 1 for index in range(len(tasks))
    }
    killed_pid = starts[victim][0] if starts[victim][0] not in ends[victim] else starts[victim][1]
    assert killed_pid in pids_before and killed_pid not in ends[victim]
    with Client(cluster) as client:
        client.wait_for_workers(2, timeout=60)  # the nanny brought a new worker up
        pids_after = set(client.run(os.getpid).values())
    assert killed_pid not in pids_after and len(pids_after) == 2


def test_the_sweep_command_on_dask_writes_what_the_local_one_writes(cluster, small_scenario_dict, tmp_path):
    import yaml

    small_scenario_dict["duration_s"] = 3.0
    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(small_scenario_dict))
    common = ["sweep", str(path), "--grid", "k_x_v=0.15:1.2:2", "--seeds", "2", "--quiet"]
    assert main([*common, "--out", str(tmp_path / "local"), "--jobs", "1"]) == 0
    assert (
        main([*common, "--out", str(tmp_path / "dask"), "--executor", "dask", "--scheduler", cluster.scheduler_address])
        == 0
    )
    local = json.loads((tmp_path / "local" / "sweep.json").read_text())
    on_dask = json.loads((tmp_path / "dask" / "sweep.json").read_text())
    assert on_dask == local


@pytest.mark.parametrize(
    "options, message",
    [
        (["--scheduler", "tcp://127.0.0.1:8786"], "--scheduler: 'tcp://127.0.0.1:8786': only with --executor dask"),
        (["--executor", "dask", "--scheduler", "127.0.0.1:8786"], "expected tcp://HOST:PORT"),
        (["--executor", "dask", "--scheduler", "tcp://127.0.0.1:99999"], "expected tcp://HOST:PORT"),
    ],
)
def test_bad_executor_options_are_named(options, message, capsys, tmp_path, small_scenario_dict):
    import yaml

    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(small_scenario_dict))
    assert main(["sweep", str(path), "--grid", "k_x_v=0.1,0.2", "--out", str(tmp_path / "out"), *options]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
    assert main(["experiment", "run", "fig08-10-four-square", "--out", str(tmp_path / "e"), *options]) == 2
    assert message in capsys.readouterr().err
