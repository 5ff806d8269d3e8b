"""What ``waveglider replay`` draws: frames titled by the episode's sea (H_s, T_p and direction
in an irregular sea), a map with the waypoints and their arrival circles or the station and
its circle, every label inside the figure, the map named after the video with its extension,
and a progress bar on stderr that ``--no-progress`` hides."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.patches import Circle

import waveglider
from waveglider import replay
from waveglider.cli import main
from waveglider.render import Renderer, sea_caption, snapshot


def short(env_id: str, steps: int = 12) -> dict:
    return replay.rollout(env_id, seed=0, steps=steps, frames=False)


def test_the_map_is_named_after_the_video_with_its_extension(tmp_path):
    assert replay.map_path(tmp_path / "run.mp4") == tmp_path / "run.mp4.map.png"
    assert replay.map_path("run.gif") != replay.map_path("run.mp4")
    out = tmp_path / "run.mp4"
    assert (
        main(
            [
                "replay",
                "--env",
                "WaveGliderWings-v1",
                "--steps",
                "2",
                "--no-video",
                "--no-progress",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert (tmp_path / "run.mp4.map.png").stat().st_size > 0
    assert not (tmp_path / "run.png").exists()


@pytest.mark.parametrize(
    "env_id", ["WaveGlider-v0", "WaveGlider-v1", "WaveGliderWaypoint-v0", "WaveGliderStation-v0"]
)
def test_every_map_label_lies_inside_the_figure(env_id):
    fig = replay.map_figure(short(env_id))
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    # Everything drawn (titles, axis labels, tick labels, legend, compass notes) ...
    drawn = fig.get_tightbbox(renderer)
    width, height = fig.get_size_inches()
    assert drawn.x0 >= 0 and drawn.y0 >= 0, drawn
    assert drawn.x1 <= width and drawn.y1 <= height, drawn
    # ... and each label on its own.
    for ax in fig.axes:
        for t in [ax.title, ax.xaxis.label, ax.yaxis.label, *ax.texts]:
            if t.get_visible() and t.get_text().strip():
                e = t.get_window_extent(renderer)
                assert e.x0 >= 0 and e.y0 >= 0, t.get_text()
                assert e.x1 <= fig.bbox.x1 and e.y1 <= fig.bbox.y1, t.get_text()


def test_the_map_draws_the_waypoints_with_their_circles_and_the_station_circle():
    result = short("WaveGliderWaypoint-v0")
    fig = replay.map_figure(result)
    ax = fig.axes[0]
    goals = np.array(result["reset_info"]["waypoints"])
    radius = waveglider.spec("WaveGliderWaypoint-v0")["config"]["arrival_radius_m"]
    circles = [p for p in ax.patches if isinstance(p, Circle)]
    assert sorted(tuple(c.center) for c in circles) == sorted((y, x) for x, y in goals)
    assert {c.radius for c in circles} == {radius}
    # Every waypoint is inside the drawn area, numbered 1 … n.
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert all(x0 < y < x1 and y0 < x < y1 for x, y in goals)
    labels = {t.get_text() for t in ax.texts}
    assert {str(k + 1) for k in range(len(goals))} <= labels
    station = replay.rollout(
        "WaveGliderStation-v0", seed=0, steps=4, frames=False, station_radius_m=6.0
    )
    (circle,) = [p for p in replay.map_figure(station).axes[0].patches if isinstance(p, Circle)]
    assert circle.radius == 6.0 and tuple(circle.center) == (0.0, 0.0)


def test_the_map_title_names_the_sea():
    irregular = short("WaveGliderWaypoint-v0", 2)
    info = irregular["reset_info"]
    title = replay.map_figure(irregular).axes[0].get_title()
    assert f"Hs = {info['significant_height_m']:.2f} m" in title
    assert f"Tp = {info['peak_period_s']:.1f} s" in title and "A = " not in title
    regular = short("WaveGlider-v0", 2)
    title = replay.map_figure(regular).axes[0].get_title()
    assert f"A = {regular['reset_info']['amplitude_m']:.2f} m" in title


def test_frames_title_an_irregular_sea_by_hs_tp_and_direction():
    import gymnasium as gym

    env = gym.make("WaveGliderStation-v0")
    _, info = env.reset(seed=3)
    renderer = Renderer()
    snap = snapshot(env.unwrapped._core)
    renderer.frame({**snap, "sea": info})
    title = renderer._figure._suptitle.get_text()
    assert sea_caption(info) in title
    assert f"Hs = {info['significant_height_m']:.2f} m" in title
    assert f"toward {info['direction_deg']:.0f}°" in title and "ω" not in title
    # Without the reset info, an irregular sea is named, never "A = 0.00 m ω = 0.00 rad/s".
    renderer.frame(snap)
    title = renderer._figure._suptitle.get_text()
    assert "irregular sea" in title and "A = 0.00" not in title
    # The goal: an arrow and its distance in the top view.
    top = renderer._figure.axes[1]
    assert any(t.get_text().startswith("goal: ") for t in top.texts)
    renderer.close()
    # A regular wave keeps its amplitude and frequency.
    env = gym.make("WaveGlider-v0")
    _, info = env.reset(seed=3)
    renderer.frame(snapshot(env.unwrapped._core))
    assert sea_caption(info) in renderer._figure._suptitle.get_text()


def test_the_replay_shows_progress_on_stderr_unless_told_not_to(tmp_path, capfd):
    args = ["replay", "--env", "WaveGliderWings-v1", "--steps", "3", "--no-video"]
    assert main([*args, "--out", str(tmp_path / "a.mp4")]) == 0
    captured = capfd.readouterr()
    assert "3/3" in captured.err and "WaveGliderWings-v1" in captured.err
    assert "3/3" not in captured.out
    assert main([*args, "--no-progress", "--out", str(tmp_path / "b.mp4")]) == 0
    assert "3/3" not in capfd.readouterr().err
