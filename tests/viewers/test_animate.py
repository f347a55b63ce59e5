"""`pigeon-swarm animate`: the top view puts every artist where the ground truth says (checked on
the rendered pixels), obstacles in a law's view turn red, and a simulate output directory or an
LCM log becomes a GIF (or, with ffmpeg, an MP4) of at least ten frames per simulated second."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest
from matplotlib.colors import to_rgba
from PIL import Image

from pigeonlcm.cli import main
from pigeonlcm.cli.simulate import write_outputs
from pigeonlcm.sim.lockstep import simulate
from pigeonlcm.viewers import animation
from pigeonlcm.viewers.animation import DETECTED_FACE, TopView, render_animation, sample_frames
from pigeonlcm.viewers.swarm_frames import ObstacleState, SceneSettings, SwarmFrame
from synthetic_logs import write_flight_log


def frame_at(time: float, detected=frozenset(), offset: float = 0.0) -> SwarmFrame:
    positions = np.array([[0.0 + offset, 0.0, 2.0], [4.0 + offset, 1.0, 2.0]])
    obstacle = ObstacleState(7, "cylinder", (2.0, 5.0, 0.0), 0.5, 3.0, (0.0, 0.0, 0.0), 0.5)
    return SwarmFrame(
        log_time_ns=int(time * 1e9),
        flight_time=time,
        positions=positions,
        roll_pitch_yaw=np.zeros((2, 3)),
        references=positions + 0.5,
        clearances=np.full(2, 3.0),
        obstacles=[obstacle],
        detected_obstacles=frozenset(detected),
        detecting_vehicles=frozenset({0}) if detected else frozenset(),
        links=[(0, 1), (1, 0)],
    )


def pixel(view: TopView, image: np.ndarray, x: float, y: float) -> np.ndarray:
    column, row = view.axes.transData.transform((x, y))
    return image[int(round(image.shape[0] - row)), int(round(column)), :3] / 255.0


def test_the_top_view_draws_vehicles_and_obstacles_where_they_are():
    settings = SceneSettings(collision_radius=1.0, avoidance_radius=1.5, vehicle_radius=0.3)
    frames = [frame_at(0.0), frame_at(1.0, detected={7}, offset=1.0)]
    view = TopView(frames, settings, "test", trail_seconds=5.0, width=5.0)
    first = view.draw(frames[0])
    assert np.allclose(pixel(view, first, 0.0, 0.0), to_rgba(view.colours[0])[:3], atol=0.02)
    assert np.allclose(pixel(view, first, 4.0, 1.0), to_rgba(view.colours[1])[:3], atol=0.02)
    assert np.allclose(pixel(view, first, 2.0, 5.0), to_rgba("0.6")[:3], atol=0.02)  # the pole, grey
    assert np.allclose(pixel(view, first, 1.3, 2.6), 1.0, atol=0.02)  # nothing there: white
    second = view.draw(frames[1])
    assert np.allclose(pixel(view, second, 1.0, 0.0), to_rgba(view.colours[0])[:3], atol=0.02)  # moved
    assert np.allclose(pixel(view, second, 0.0, 0.0), 1.0, atol=0.05) or not np.allclose(
        pixel(view, second, 0.0, 0.0), to_rgba(view.colours[0])[:3], atol=0.02
    )
    assert np.allclose(pixel(view, second, 2.0, 5.0), to_rgba(DETECTED_FACE)[:3], atol=0.02)  # in view: red
    assert view.rings[0].get_edgecolor()[:3] == pytest.approx(to_rgba(animation.DETECTING_RING)[:3])
    assert len(view.links.get_segments()) == 2
    assert view.clock.get_text() == "t =   1.00 s"
    trail_x, _ = view.trails[0].get_data()
    assert list(trail_x) == [0.0, 1.0]


def test_frames_are_taken_at_the_asked_rate_of_simulated_time():
    frames = [frame_at(index * 0.02) for index in range(251)]  # 5 s at 50 Hz
    chosen = sample_frames(frames, 10.0)
    assert [frame.flight_time for frame in chosen] == pytest.approx([index * 0.1 for index in range(51)])


def run_directory(tmp_path, small_scenario_dict):
    small_scenario_dict["duration_s"] = 4.0
    result = simulate(small_scenario_dict, seed=1)
    directory = tmp_path / "run"
    directory.mkdir()
    write_outputs(result, str(directory))
    return directory


def test_a_simulate_run_animates_to_a_gif_of_ten_frames_per_simulated_second(tmp_path, small_scenario_dict, capsys):
    directory = run_directory(tmp_path, small_scenario_dict)
    still = tmp_path / "frame.png"
    assert main(["animate", str(directory), "--quiet", "--frame", str(still)]) == 0
    with Image.open(directory / "animation.gif") as gif:
        assert gif.n_frames == 41  # 0 to 4 s at 10 per simulated second
        assert gif.info["duration"] == 100
    assert Image.open(still).size[0] == 600  # 6 in at 100 dpi
    assert "41 frames, 4.0 s of flight" in capsys.readouterr().out
    assert (
        main(["animate", str(directory), "--quiet", "--fps", "25", "--speed", "2", "--out", str(tmp_path / "f.gif")])
        == 0
    )
    with Image.open(tmp_path / "f.gif") as gif:
        assert gif.n_frames == 101 and gif.info["duration"] == 20  # 50 frames per second of playback


def test_an_lcm_log_animates_with_a_progress_bar(tmp_path, capsys):
    log = tmp_path / "flight.lcmlog"
    write_flight_log(log, seconds=2.0)
    assert main(["animate", str(log)]) == 0
    with Image.open(tmp_path / "flight.gif") as gif:
        assert gif.n_frames == 21
    assert "animate [" in capsys.readouterr().err


def test_an_mp4_needs_ffmpeg_and_says_so(tmp_path, small_scenario_dict, monkeypatch, capsys):
    directory = run_directory(tmp_path, small_scenario_dict)
    monkeypatch.setattr(animation.shutil, "which", lambda name: None)
    assert main(["animate", str(directory), "--quiet", "--out", str(tmp_path / "a.mp4")]) == 2
    assert "MP4 needs ffmpeg" in capsys.readouterr().err
    assert sorted(path.name for path in tmp_path.iterdir()) == ["run"]


def test_an_mp4_with_ffmpeg(tmp_path, small_scenario_dict):
    if shutil.which("ffmpeg") is None or shutil.which("ffprobe") is None:
        pytest.skip("ffmpeg is not installed (PIGEON_SETUP_FFMPEG=1 tools/setup.sh)")
    directory = run_directory(tmp_path, small_scenario_dict)
    assert main(["animate", str(directory), "--quiet", "--out", str(tmp_path / "a.mp4")]) == 0
    probe = subprocess.run(
        [
            "ffprobe",
            "-v",
            "error",
            "-count_frames",
            "-select_streams",
            "v:0",
            "-show_entries",
            "stream=nb_read_frames,codec_name",
            "-of",
            "csv=p=0",
            str(tmp_path / "a.mp4"),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    codec, frames = probe.stdout.strip().split(",")
    assert codec == "h264" and int(frames) == 41


@pytest.mark.parametrize(
    "arguments, message",
    [
        (["missing-dir"], "No such file or directory"),
        (["EMPTY"], "expected a simulate or launch output directory"),
        (["RUN", "--out", "x.avi"], "expected a .gif or .mp4 file name"),
        (["RUN", "--start", "50"], "no sample of the run in that span"),
    ],
)
def test_bad_input_is_named(arguments, message, tmp_path, small_scenario_dict, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "EMPTY").mkdir()
    if "RUN" in arguments:
        run_directory(tmp_path, small_scenario_dict)
        arguments = ["run" if argument == "RUN" else argument for argument in arguments]
    assert main(["animate", *arguments, "--quiet"]) == 2
    assert message in capsys.readouterr().err
    assert not list(tmp_path.glob("**/*.gif")) and not list(tmp_path.glob("**/.*partial*"))


def test_too_few_frames_per_second_is_refused(tmp_path):
    with pytest.raises(SystemExit) as raised:
        main(["animate", str(tmp_path), "--fps", "5"])
    assert raised.value.code == 2
    with pytest.raises(ValueError, match="at least 10"):
        render_animation([frame_at(0.0)], SceneSettings(), str(tmp_path / "a.gif"), frames_per_second=5)
