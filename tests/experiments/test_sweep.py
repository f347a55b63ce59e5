"""Parameter sweeps: the grid syntax, parameter paths into a scenario, a real sweep in parallel whose
cells differ as the physics says they must, the heatmaps, and the `pigeon-swarm sweep` command."""

import json

import pytest

from pigeonlcm import Scenario, ScenarioError
from pigeonlcm.cli import main
from pigeonlcm.experiments.sweep import GridAxis, apply_parameter, parameter_path, parse_grid, sweep
from pigeonlcm.experiments.tasks import deep_merge

# One vehicle flying along -Y at 1 m/s at a parked quadrotor 0.1 m off its line, for 12 s.
TARGET = {
    "name": "target",
    "duration_s": 12.0,
    "vehicles": {"count": 1, "initial_positions": [[0.0, 5.0, 2.0]]},
    "formation": {
        "offsets": [[0.0, 0.0, 0.0]],
        "center": {"start": [0.0, 5.0, 2.0], "velocity": [0.0, -1.0, 0.0], "start_time_s": 1.0},
    },
    "obstacles": [{"quadrotor": True, "center": [0.1, 0.0, 2.0]}],
    "gains": {"k_x_v": 0.6, "k_y_v": -0.2},
}


def test_grid_syntax():
    axis = parse_grid("k_x_v=0.1:1.5:8")
    assert axis.name == "k_x_v" and len(axis.values) == 8
    assert axis.values[0] == pytest.approx(0.1) and axis.values[-1] == pytest.approx(1.5)
    assert parse_grid("k_y_v=-2:-0.05:8").values[-1] == pytest.approx(-0.05)
    assert parse_grid("controller.obstacle_gain=1,2.5,4").values == [1.0, 2.5, 4.0]
    assert parse_grid("R_o=2:3:1").values == [2.0]
    for bad in (
        "k_x_v",
        "k_x_v=",
        "=1,2",
        "k_x_v=1:2",
        "k_x_v=1:2:0",
        "k_x_v=1:2:2.5",
        "k_x_v=a,b",
        "k_x_v=1:2:3:4",
        "k_x_v=nan,1",
        "bad..path=1",
    ):
        with pytest.raises(ValueError, match="grid|parameter"):
            parse_grid(bad)


def test_parameter_paths():
    assert parameter_path("k_x_v") == ["gains", "k_x_v"]
    assert parameter_path("controller.obstacle_gain") == ["controller", "obstacle_gain"]
    assert parameter_path("obstacles[0].speed") == ["obstacles", 0, "speed"]
    assert parameter_path("formation.center.velocity[1]") == ["formation", "center", "velocity", 1]
    with pytest.raises(ValueError):
        parameter_path("obstacles[x].speed")


def test_apply_parameter_and_deep_merge():
    data = Scenario.from_dict(TARGET).to_dict()
    apply_parameter(data, "k_x_v", 1.25)
    apply_parameter(data, "controller.horizon_steps", 30.0)
    apply_parameter(data, "formation.center.velocity[1]", -0.5)
    apply_parameter(data, "vehicles.count", 1.0)
    assert data["gains"]["k_x_v"] == 1.25
    assert data["controller"]["horizon_steps"] == 30 and isinstance(data["controller"]["horizon_steps"], int)
    assert data["formation"]["center"]["velocity"][1] == -0.5
    assert isinstance(data["vehicles"]["count"], int)
    with pytest.raises(ScenarioError):
        apply_parameter(data, "obstacles[3].radius", 1.0)
    with pytest.raises(ScenarioError):
        apply_parameter(data, "duration_s.x", 1.0)
    merged = deep_merge({"gains": {"k_x_v": 1.0, "R_o": 2.0}, "name": "a"}, {"gains": {"k_x_v": 0.5}, "name": "b"})
    assert merged == {"gains": {"k_x_v": 0.5, "R_o": 2.0}, "name": "b"}


@pytest.fixture(scope="module")
def steering_sweep():
    """k3d = 0 switches the obstacle steering off: that vehicle flies into the quadrotor."""
    scenario = Scenario.from_dict(TARGET)
    return sweep(scenario, [GridAxis("k3d", [0.0, 1.0]), GridAxis("k_y_v", [-0.2, -0.6])], seeds=[1, 2], jobs=2)


def test_sweep_cells_follow_the_physics(steering_sweep):
    cells = {(cell.parameters["k3d"], cell.parameters["k_y_v"]): cell for cell in steering_sweep.cells}
    assert list(cells) == [(0.0, -0.2), (0.0, -0.6), (1.0, -0.2), (1.0, -0.6)]  # the last axis fastest
    for k_y_v in (-0.2, -0.6):
        blind, steering = cells[0.0, k_y_v].summary, cells[1.0, k_y_v].summary
        assert blind["success_rate"] == 0.0 and blind["collisions"]["vehicle_obstacle"] >= 2
        assert steering["success_rate"] == 1.0 and steering["collisions"]["vehicle_obstacle"] == 0
        assert steering["min_obstacle_clearance_m"]["worst"] > blind["min_obstacle_clearance_m"]["worst"]
    assert all(cell.summary["runs"] == 2 and len(cell.runs) == 2 for cell in steering_sweep.cells)
    grid = steering_sweep.grid(lambda summary: summary["success_rate"])
    assert grid.shape == (2, 2) and grid.tolist() == [[0.0, 0.0], [1.0, 1.0]]


def test_parallel_sweep_matches_the_serial_one(steering_sweep):
    scenario = Scenario.from_dict(TARGET)
    serial = sweep(scenario, [GridAxis("k3d", [1.0]), GridAxis("k_y_v", [-0.6])], seeds=[2], jobs=1)
    parallel_cell = [cell for cell in steering_sweep.cells if cell.parameters == {"k3d": 1.0, "k_y_v": -0.6}][0]
    assert serial.cells[0].runs[0] == parallel_cell.runs[1]  # same seed, same run, bit for bit


def test_sweep_checks_every_grid_point_before_running():
    with pytest.raises(ScenarioError) as error:
        sweep(Scenario.from_dict(TARGET), [GridAxis("R_o", [1.0, -1.0])], seeds=[1])
    assert error.value.path == "gains.R_o"


def test_sweep_command_writes_json_and_heatmaps(tmp_path, capsys):
    scenario_path = tmp_path / "target.yaml"
    scenario_path.write_text(json.dumps(TARGET))  # JSON is YAML
    out = tmp_path / "sweep"
    assert (
        main(
            [
                "sweep",
                str(scenario_path),
                "--grid",
                "k3d=0,1",
                "--grid",
                "k_y_v=-0.6:-0.2:2",
                "--seeds",
                "1",
                "--jobs",
                "2",
                "--quiet",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    table = capsys.readouterr().out
    assert "k3d" in table and "success" in table
    data = json.loads((out / "sweep.json").read_text())
    assert [axis["name"] for axis in data["axes"]] == ["k3d", "k_y_v"] and len(data["cells"]) == 4
    for name in ("success_rate", "min_inter_vehicle_distance", "min_obstacle_clearance", "recovery_time"):
        png = out / f"{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size < 200_000
    # One axis: line plots instead of heatmaps.
    assert (
        main(
            [
                "sweep",
                str(scenario_path),
                "--grid",
                "k3d=0,1",
                "--seeds",
                "1",
                "--quiet",
                "--out",
                str(tmp_path / "line"),
            ]
        )
        == 0
    )
    assert (tmp_path / "line" / "success_rate.png").exists()


def test_sweep_command_rejects_bad_grids(tmp_path, capsys):
    scenario_path = tmp_path / "target.yaml"
    scenario_path.write_text(json.dumps(TARGET))
    assert main(["sweep", str(scenario_path), "--grid", "k_x_v=1:2", "--quiet", "--out", str(tmp_path / "x")]) == 2
    assert "--grid" in capsys.readouterr().err
    assert (
        main(
            [
                "sweep",
                str(scenario_path),
                "--grid",
                "k_x_v=1,2",
                "--grid",
                "k_x_v=3",
                "--quiet",
                "--out",
                str(tmp_path / "x"),
            ]
        )
        == 2
    )
    assert main(["sweep", str(scenario_path), "--grid", "R_o=-1,1", "--quiet", "--out", str(tmp_path / "x")]) == 2
    assert "gains.R_o" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
