"""``waveglider replay``: one rollout of a policy on an id, as a video (MP4 or GIF, with the
``video`` extra) and a map of the trajectory (course, waypoints, current arrow).

A policy is ``"scripted"`` (a plain controller of the observation, by name) or a saved run:
a directory with an SB3 ``model.zip``, its ``vecnormalize.pkl`` (if the run normalised
observations) and its ``run.json`` (env id and kwargs, algorithm, frame stack, residual),
played through :func:`waveglider.policy.load_policy`, the one loader of a saved run that the
project's evaluation harness and the RLlib evaluation use too, so a replay plays the policy
the evaluation scored; its metric is :func:`waveglider.policy.episode_metric`, the harness's.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import numpy as np

from waveglider.errors import InvalidInputError
from waveglider.policy import (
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
    "SPEED_METRIC",
    "STATION_METRIC",
    "WAYPOINT_METRIC",
    "EnvMismatchError",
    "Policy",
    "RunInfo",
    "VideoWriter",
    "episode_metric",
    "load_policy",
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
    **kwargs: Any,
) -> dict[str, Any]:
    """One episode of ``policy`` (``"scripted"`` or a saved run, see :func:`load_policy`) on
    ``env_id`` (default: the run's id) with the run's env kwargs updated by ``kwargs``:
    positions, the return, the main metric (:func:`episode_metric`, over ``steps`` × the
    control step when ``steps`` is given), the reset info and, with ``frames``, RGB frames —
    handed to ``on_frame`` one at a time as they are drawn (``result["frames"]`` then stays
    empty), or else collected in ``result["frames"]``."""
    import gymnasium as gym

    import waveglider

    env_id, run_kwargs = resolve_env(env_id, policy)
    env = gym.make(env_id, render_mode="rgb_array" if frames else None, **{**run_kwargs, **kwargs})
    images: list[np.ndarray] = []
    emit = on_frame if on_frame is not None else images.append
    if str(policy) == "scripted":
        act = scripted_policy(env)
    else:
        batch = load_policy(policy)

        def act(o: np.ndarray) -> np.ndarray:
            return np.asarray(batch(o[None, :]))[0]

    try:
        obs, info = env.reset(seed=seed)
        core = env.unwrapped._core
        positions = [core.snapshot()["position"]]
        if frames:
            emit(env.render())
        total = progress = distance = 0.0
        reached = played = 0
        termination = ""
        limit = steps or env.spec.max_episode_steps
        last: dict[str, Any] = {}
        for _ in range(limit):
            obs, reward, terminated, truncated, last = env.step(act(obs))
            total += reward
            progress += last["progress_m"]
            distance += last.get("distance_m", 0.0)
            reached = int(last.get("waypoint", reached))
            played += 1
            positions.append(core.snapshot()["position"])
            if frames:
                emit(env.render())
            if terminated:
                termination = str(last.get("termination", ""))
            if terminated or truncated:
                break
        dt = env.unwrapped.dt
    finally:
        env.close()
    metric_name = waveglider.spec(env_id)["metric"]
    metric = episode_metric(
        metric_name,
        progress_m=progress,
        duration_s=limit * dt,
        waypoints_reached=reached,
        waypoint_count=len(info.get("waypoints", [])),
        mean_distance_m=distance / max(played, 1),
    )
    return {
        "env_id": env_id,
        "positions": np.array(positions),
        "reward": total,
        "progress_m": progress,
        "metric": metric,
        "metric_name": metric_name,
        "steps": played,
        "termination": termination,
        "reset_info": info,
        "last_info": last,
        "frames": images,
        "dt": dt,
    }


def map_path(video: str | Path) -> Path:
    """The map written beside the video ``video``: the same name with ``.png``."""
    return Path(video).with_suffix(".png")


def plot_map(result: dict[str, Any], path: str | Path) -> None:
    """The trajectory seen from above, with the waypoints, the mean wave direction and the
    current as arrows."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6, 6))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    p = result["positions"]
    # North (x) up, east (y) to the right.
    ax.plot(p[:, 1], p[:, 0], "-", color="C0", label="track")
    ax.plot(p[0, 1], p[0, 0], "o", color="C0")
    info = result["reset_info"]
    for k, (x, y) in enumerate(info.get("waypoints", [])):
        ax.plot(y, x, "s", color="C3")
        ax.annotate(str(k + 1), (y, x), textcoords="offset points", xytext=(5, 5))
    span = max(5.0, float(np.ptp(p[:, :2], axis=0).max()))
    origin = np.array([p[0, 1] - 0.3 * span, p[0, 0] + 0.3 * span])

    def arrow(at: np.ndarray, toward_deg: float, text: str, color: str) -> None:
        d = math.radians(toward_deg)
        tip = at + 0.15 * span * np.array([math.sin(d), math.cos(d)])
        ax.annotate("", tip, at, arrowprops={"arrowstyle": "->", "color": color})
        ax.text(*at, text, color=color)

    if "direction_deg" in info:
        arrow(
            origin, info["direction_deg"], f"waves, Hs {info['significant_height_m']:.2f} m", "C2"
        )
        arrow(
            origin - np.array([0, 0.1 * span]),
            info["current_direction_deg"],
            f"current {info['current_speed_m_s']:.2f} m/s",
            "C1",
        )
    ax.set_xlabel("y, east (m)")
    ax.set_ylabel("x, north (m)")
    ax.set_aspect("equal", adjustable="datalim")
    duration = (len(p) - 1) * result["dt"]
    ax.set_title(f"{result['env_id']}: {duration:.0f} s, return {result['reward']:.2f}")
    fig.savefig(path, dpi=100)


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
