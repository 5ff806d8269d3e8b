"""``waveglider replay``: one rollout of a policy on an id, as a video (MP4 or GIF, with the
``video`` extra) and a map of the trajectory (course, waypoints, current arrow).

A policy is ``"scripted"`` (a plain controller of the observation, by name) or a saved run:
a directory with an SB3 ``model.zip``, its ``vecnormalize.pkl`` (if the run normalised
observations) and its ``run.json`` (env id and kwargs, algorithm — PPO, SAC or the
recurrent ``ppo_lstm`` — frame stack, residual, privileged critic), played through
:func:`waveglider.policy.load_policy`, the one loader of a saved run that the project's
evaluation harness and the RLlib evaluation use too, so a replay plays the policy the
evaluation scored; its metric is :func:`waveglider.policy.episode_metric`, the harness's.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import numpy as np

from waveglider.errors import InvalidInputError
from waveglider.policy import (
    RETURN_METRIC,
    SPEED_METRIC,
    STATION_METRIC,
    WAYPOINT_METRIC,
    EnvMismatchError,
    Policy,
    RunInfo,
    episode_metric,
    load_policy,
    read_run,
    residual_actions,
)

__all__ = [  # the loader's names, re-exported where the replay has always offered them
    "RETURN_METRIC",
    "SPEED_METRIC",
    "STATION_METRIC",
    "WAYPOINT_METRIC",
    "EnvMismatchError",
    "Policy",
    "RunInfo",
    "VideoWriter",
    "episode_metric",
    "load_policy",
    "map_figure",
    "map_path",
    "plot_map",
    "read_run",
    "residual_actions",
    "resolve_env",
    "rollout",
    "scripted_policy",
    "write_video",
]


def resolve_env(
    env_id: str | None, policy: str | Path = "scripted", argument: str = "env_id"
) -> tuple[str, dict[str, Any]]:
    """The env id and kwargs to play ``policy`` on: a saved run's own (``run.json``), which
    ``env_id`` may repeat but not contradict (:class:`EnvMismatchError`, naming
    ``argument``); ``env_id`` or ``WaveGlider-v1`` for the scripted policy."""
    if str(policy) == "scripted":
        return env_id or "WaveGlider-v1", {}
    run = read_run(policy)
    if run.env_id is None:
        return env_id or "WaveGlider-v1", {}
    if env_id is not None and env_id != run.env_id:
        raise EnvMismatchError(argument, run.env_id, env_id, run.directory)
    return run.env_id, run.env_kwargs


def scripted_policy(env: Any) -> Any:
    """A plain controller of the observation, by name: stops at 20°, a third of full thrust,
    and (where the rudder is an action) a P steer on the bearing of the goal, or on the
    course −x on the transit task."""
    names = env.unwrapped.observation_names
    actions = env.unwrapped.action_names
    spec = {a["name"]: a for a in env.unwrapped.task_spec["actions"]}
    stop = 2.0 * 20.0 / spec["limit1"]["high"] - 1.0

    def act(obs: np.ndarray) -> np.ndarray:
        a = np.zeros(len(actions), np.float32)
        a[actions.index("limit1")] = stop
        a[actions.index("limit2")] = stop
        if "thrust" in actions:
            a[actions.index("thrust")] = -1.0 / 3.0
        if "rudder" in actions:
            if "goal_forward" in names:
                error = math.atan2(
                    obs[names.index("goal_starboard")], obs[names.index("goal_forward")]
                )
            else:
                # Heading error to the course ψ = 180°: positive when left of it.
                error = -math.atan2(
                    obs[names.index("sin_heading")], -obs[names.index("cos_heading")]
                )
            a[actions.index("rudder")] = np.clip(3.0 * error, -1.0, 1.0)
        return a

    return act


def rollout(
    env_id: str | None = None,
    policy: str | Path = "scripted",
    seed: int = 0,
    steps: int | None = None,
    frames: bool = True,
    on_frame: Callable[[np.ndarray], None] | None = None,
    progress: bool = False,
    **kwargs: Any,
) -> dict[str, Any]:
    """One episode of ``policy`` (``"scripted"`` or a saved run, see :func:`load_policy`) on
    ``env_id`` (default: the run's id) with the run's env kwargs updated by ``kwargs``:
    positions, the actions played (float32, one row per step), the return, the main metric
    (:func:`episode_metric`, over ``steps`` × the control step when ``steps`` is given), the
    reset info, the id's task and configuration and, with ``frames``, RGB frames (titled by
    the episode's sea) — handed to ``on_frame`` one at a time as they are drawn
    (``result["frames"]`` then stays empty), or else collected in ``result["frames"]``.
    ``progress`` shows a progress bar of the steps on stderr."""
    import gymnasium as gym
    from tqdm import tqdm

    import waveglider
    from waveglider.render import Renderer, snapshot

    env_id, run_kwargs = resolve_env(env_id, policy)
    env = gym.make(env_id, **{**run_kwargs, **kwargs})
    images: list[np.ndarray] = []
    emit = on_frame if on_frame is not None else images.append
    if str(policy) == "scripted":
        act = scripted_policy(env)
    else:
        # A new policy for this one episode: a frame stack or an LSTM state starts at its
        # reset, as in the harness (the loop below stops at the episode's end).
        batch = load_policy(policy)

        def act(o: np.ndarray) -> np.ndarray:
            return np.asarray(batch(o[None, :]))[0]

    renderer = Renderer() if frames else None
    try:
        obs, info = env.reset(seed=seed)
        core = env.unwrapped._core

        def draw() -> None:
            # The env's own frame, with the episode's sea (reset info) for the title.
            emit(renderer.frame({**snapshot(core), "sea": info}))

        positions = [core.snapshot()["position"]]
        played_actions: list[np.ndarray] = []
        if renderer is not None:
            draw()
        total = progress_m = distance = 0.0
        reached = played = 0
        termination = ""
        limit = steps or env.spec.max_episode_steps
        last: dict[str, Any] = {}
        bar = tqdm(total=limit, desc=env_id, unit="step", file=sys.stderr, disable=not progress)
        with bar:
            for _ in range(limit):
                action = np.array(act(obs), dtype=np.float32)
                played_actions.append(action)
                obs, reward, terminated, truncated, last = env.step(action)
                total += reward
                progress_m += last["progress_m"]
                distance += last.get("distance_m", 0.0)
                reached = int(last.get("waypoint", reached))
                played += 1
                positions.append(core.snapshot()["position"])
                if renderer is not None:
                    draw()
                bar.update()
                if terminated:
                    termination = str(last.get("termination", ""))
                if terminated or truncated:
                    break
        dt = env.unwrapped.dt
        config = dict(env.unwrapped.task_spec.get("config", {}))
    finally:
        env.close()
        if renderer is not None:
            renderer.close()
    spec = waveglider.spec(env_id)
    metric_name = spec["metric"]
    metric = episode_metric(
        metric_name,
        progress_m=progress_m,
        duration_s=limit * dt,
        waypoints_reached=reached,
        waypoint_count=len(info.get("waypoints", [])),
        mean_distance_m=distance / max(played, 1),
        episode_return=total,
    )
    return {
        "env_id": env_id,
        "task": spec["task"],
        "config": config,
        "positions": np.array(positions),
        "actions": np.array(played_actions).reshape(played, -1),
        "reward": total,
        "progress_m": progress_m,
        "metric": metric,
        "metric_name": metric_name,
        "steps": played,
        "waypoints_reached": reached,
        "termination": termination,
        "reset_info": info,
        "last_info": last,
        "frames": images,
        "dt": dt,
    }


def map_path(video: str | Path) -> Path:
    """The map written beside the video ``video``: its full name (extension included) with
    ``.map.png``, so ``rollout.mp4`` and ``rollout.gif`` have maps of their own
    (``rollout.mp4.map.png``, ``rollout.gif.map.png``)."""
    video = Path(video)
    return video.with_name(video.name + ".map.png")


def map_figure(result: dict[str, Any]) -> Any:
    """The trajectory of a :func:`rollout` seen from above (north up, east right): the track
    from its start, the waypoints in order with their arrival circles (filled once reached),
    the station with its circle, and beside the map a compass of the mean wave direction and
    the current; the title names the id, the duration, the return and the sea (H_s, T_p and
    direction, or A and ω). Every label lies inside the figure (constrained layout)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle

    from waveglider.render import sea_caption

    fig = Figure(figsize=(7.5, 6), layout="constrained")
    fig.get_layout_engine().set(w_pad=0.12, h_pad=0.12)  # inches around every label
    FigureCanvasAgg(fig)
    ax, compass = fig.subplots(1, 2, width_ratios=(4, 1))
    p = result["positions"]
    info = result["reset_info"]
    config = result.get("config", {})
    # North (x) up, east (y) to the right.
    ax.plot(p[:, 1], p[:, 0], "-", color="C0", label="track")
    ax.plot(p[0, 1], p[0, 0], "o", color="C0", label="start")
    goals = [tuple(w) for w in info.get("waypoints", [])]
    if str(result.get("task", "")).startswith("Station") and goals:
        (sx, sy), radius = goals[0], float(config.get("station_radius_m", 0.0))
        ax.plot(sy, sx, "*", color="C3", markersize=12, label="station")
        if radius > 0:
            ax.add_patch(
                Circle(
                    (sy, sx),
                    radius,
                    fill=False,
                    ls="--",
                    color="C3",
                    label=f"station radius {radius:g} m",
                )
            )
    elif goals:
        route = np.array([p[0, :2], *goals])
        ax.plot(route[:, 1], route[:, 0], ":", color="0.5", lw=1, label="route")
        radius = float(config.get("arrival_radius_m", 0.0))
        reached = int(result.get("waypoints_reached", 0))
        for k, (x, y) in enumerate(goals):
            done = k < reached
            ax.plot(y, x, "s", color="C3", mfc="C3" if done else "white", label=None)
            if radius > 0:
                ax.add_patch(Circle((y, x), radius, fill=False, color="C3", lw=0.8, alpha=0.6))
            ax.annotate(str(k + 1), (y, x), textcoords="offset points", xytext=(6, 6))
        ax.plot([], [], "s", color="C3", mfc="white", label="waypoint (filled: reached)")
    ax.set_xlabel("y, east (m)")
    ax.set_ylabel("x, north (m)")
    # Equal scales on a square box that holds everything drawn (track, goals and circles).
    ax.autoscale_view()
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    half = max(x1 - x0, y1 - y0, 1.0) / 2
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_aspect("equal", adjustable="box")
    ax.legend(loc="best", fontsize=8)
    duration = (len(p) - 1) * result["dt"]
    title = f"{result['env_id']}: {duration:.0f} s, return {result['reward']:.2f}"
    if "significant_height_m" in info or "amplitude_m" in info:
        title += "\n" + sea_caption(info)
    ax.set_title(title, fontsize=10)

    compass.set_xlim(-1.3, 1.3)
    compass.set_ylim(-4.2, 1.3)
    compass.set_aspect("equal")
    compass.axis("off")
    compass.add_patch(Circle((0, 0), 1.0, fill=False, color="0.7"))
    compass.text(0, 1.1, "N", ha="center", va="bottom", fontsize=8)
    lines = []
    arrows = [("direction_deg", "C2", "waves\ntoward {:.0f}°")]
    arrows.append(("current_direction_deg", "C1", "current\ntoward {:.0f}°"))
    for key, color, text in arrows:
        if key not in info:
            continue
        d = math.radians(info[key])
        compass.annotate(
            "",
            (0.9 * math.sin(d), 0.9 * math.cos(d)),
            (0, 0),
            arrowprops={"arrowstyle": "->", "color": color, "lw": 1.5},
        )
        lines.append((text.format(info[key]), color))
    if "current_speed_m_s" in info:
        lines.append((f"{info['current_speed_m_s']:.2f} m/s", "C1"))
    if not lines:
        lines.append(("waves\ntoward +x", "C2"))
        compass.annotate(
            "", (0, 0.9), (0, 0), arrowprops={"arrowstyle": "->", "color": "C2", "lw": 1.5}
        )
    y = -1.5
    for text, color in lines:
        compass.text(0, y, text, ha="center", va="top", fontsize=8, color=color)
        y -= 0.5 * (text.count("\n") + 1) + 0.2
    return fig


def plot_map(result: dict[str, Any], path: str | Path) -> None:
    """Writes :func:`map_figure` of ``result`` to ``path`` (PNG)."""
    map_figure(result).savefig(path, dpi=100)


class VideoWriter:
    """Writes RGB frames to an MP4 or a GIF (by the suffix) as they come, holding none of
    them: ``writer(frame)`` appends one, :meth:`close` finishes the file. Needs the ``video`` extra (moviepy, which brings imageio and its ffmpeg)."""

    def __init__(self, path: str | Path, fps: float) -> None:
        try:
            import imageio.v2 as imageio
        except ImportError:
            raise InvalidInputError(
                'writing a video needs moviepy: pip install "waveglider[video]"'
            ) from None
        self.path = Path(path)
        self.frames = 0
        if self.path.suffix.lower() == ".gif":
            self._writer = imageio.get_writer(self.path, mode="I", duration=1000.0 / fps, loop=0)
        else:
            self._writer = imageio.get_writer(
                self.path, format="FFMPEG", mode="I", fps=fps, codec="libx264", macro_block_size=1
            )

    def __call__(self, frame: np.ndarray) -> None:
        self._writer.append_data(np.asarray(frame))
        self.frames += 1

    def close(self) -> None:
        self._writer.close()


def write_video(frames: Iterable[np.ndarray], path: str | Path, fps: float) -> None:
    """MP4 or GIF (by the suffix) of RGB frames, streamed through :class:`VideoWriter`."""
    writer = VideoWriter(path, fps)
    try:
        for frame in frames:
            writer(frame)
    finally:
        writer.close()
