"""``waveglider replay``: one rollout of a policy on an id, as a video (MP4 or GIF, with the
``video`` extra) and a map of the trajectory (course, waypoints, current arrow).

A policy is ``"scripted"`` (a plain controller of the observation, by name) or a directory
with an SB3 ``model.zip`` (and ``vecnormalize.pkl`` if the run normalised observations)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from waveglider.errors import InvalidInputError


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


def load_policy(directory: str | Path, env: Any) -> Any:
    """The deterministic policy of an SB3 run directory (``model.zip``)."""
    import json

    from stable_baselines3 import PPO, SAC

    directory = Path(directory)
    path = directory / "model.zip"
    if not path.exists():
        raise InvalidInputError(f"policy: no model.zip in {str(directory)!r}")
    algorithm = "PPO"
    run = directory / "run.json"
    if run.exists():
        algorithm = json.loads(run.read_text()).get("algorithm", "PPO")
    model = (SAC if algorithm.upper() == "SAC" else PPO).load(path, device="cpu")
    stats = None
    norm = directory / "vecnormalize.pkl"
    if norm.exists():
        import pickle

        with norm.open("rb") as f:
            stats = pickle.load(f)

    def act(obs: np.ndarray) -> np.ndarray:
        x = obs
        if stats is not None:
            x = np.clip(
                (obs - stats.obs_rms.mean) / np.sqrt(stats.obs_rms.var + stats.epsilon),
                -stats.clip_obs,
                stats.clip_obs,
            ).astype(np.float32)
        action, _ = model.predict(x, deterministic=True)
        return action

    return act


def rollout(
    env_id: str,
    policy: str = "scripted",
    seed: int = 0,
    steps: int | None = None,
    frames: bool = True,
    **kwargs: Any,
) -> dict[str, Any]:
    """One episode: positions, rewards, the reset info and (``frames``) RGB frames."""
    import gymnasium as gym

    env = gym.make(env_id, render_mode="rgb_array" if frames else None, **kwargs)
    act = scripted_policy(env) if policy == "scripted" else load_policy(policy, env)
    obs, info = env.reset(seed=seed)
    core = env.unwrapped._core
    positions = [core.snapshot()["position"]]
    images = [env.render()] if frames else []
    total = 0.0
    limit = steps or env.spec.max_episode_steps
    last: dict[str, Any] = {}
    for _ in range(limit):
        obs, reward, terminated, truncated, last = env.step(act(obs))
        total += reward
        positions.append(core.snapshot()["position"])
        if frames:
            images.append(env.render())
        if terminated or truncated:
            break
    env.close()
    return {
        "env_id": env_id,
        "positions": np.array(positions),
        "reward": total,
        "reset_info": info,
        "last_info": last,
        "frames": images,
        "dt": env.unwrapped.dt,
    }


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


def write_video(frames: list[np.ndarray], path: str | Path, fps: float) -> None:
    """MP4 or GIF (by the suffix) of RGB frames, with moviepy (the ``video`` extra)."""
    try:
        from moviepy import ImageSequenceClip
    except ImportError:
        raise InvalidInputError(
            'writing a video needs moviepy: pip install "waveglider[video]"'
        ) from None
    clip = ImageSequenceClip(list(frames), fps=fps)
    if str(path).lower().endswith(".gif"):
        clip.write_gif(str(path), fps=fps, logger=None)
    else:
        clip.write_videofile(str(path), fps=fps, logger=None, audio=False)
