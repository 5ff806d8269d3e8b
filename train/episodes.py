"""The evaluation harness of the irregular-sea ids (``WaveGlider-v1``, ``WaveGliderWings-v1``,
``WaveGliderWaypoint-v0``, ``WaveGliderStation-v0``): a policy over seeded episodes, stepped
in one Rust batch, scored on the id's main metric.

Each of these ids draws its sea (JONSWAP Hs, Tp, direction, spreading, current) and its goals
per episode from the episode's seed, so a *held-out set* is a range of seeds:

- held-out: seeds ``HELD_OUT_SEED`` + 0 … n − 1 (900 000 …);
- tuning of the classical controllers: ``TUNING_SEED`` + 0 … (400 000 …);
- training: the SB3 VecEnv seeded with the run's seed (0 …), whose later episodes continue
  from those seeds' streams — far from both sets above.

A *policy* maps a batch of observations (num_envs, obs_dim) to actions in [−1, 1]; learned
and classical policies go through :func:`run`, so their numbers compare. The main metric of
each id comes from the core's spec (``waveglider.spec(env_id)["metric"]``):

- transit (``*-v1``): mean speed made good against the waves, progress along −x over the
  whole episode time (m/s);
- waypoints: the fraction of waypoints reached; ties are broken by ``time_s``, the time to
  the last waypoint (the episode's length when not completed);
- station: the mean distance from the station over the episode (m, lower is better).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import waveglider
from train.harness import mean_ci95
from waveglider.vector import WaveGliderVectorEnv

Policy = Callable[[np.ndarray], np.ndarray]

HELD_OUT_SEED = 900_000
"""First seed of the held-out episodes."""

TUNING_SEED = 400_000
"""First seed of the episodes the classical controllers are tuned on."""

TASK_IDS = (
    "WaveGliderWings-v1",
    "WaveGlider-v1",
    "WaveGliderWaypoint-v0",
    "WaveGliderStation-v0",
)
"""The ids this harness evaluates (the v0 ids have :mod:`train.harness`)."""

SEA_KEYS = (
    "significant_height_m",
    "peak_period_s",
    "direction_deg",
    "spreading_s",
    "current_speed_m_s",
    "current_direction_deg",
)
"""The per-episode draws recorded with each episode (reset info keys)."""


@dataclass
class TaskEpisode:
    """One evaluation episode of an irregular-sea id."""

    env_id: str
    seed: int
    sea: dict[str, float]
    progress_m: float
    energy_j: float
    reward: float
    duration_s: float
    """The episode's full length (max_episode_steps × control_dt)."""
    elapsed_s: float
    """Time until the episode ended (completion, a fault or the time limit)."""
    termination: str
    waypoints_reached: int
    waypoint_count: int
    mean_distance_m: float
    """Mean distance from the goal over the steps played (station: the station)."""
    actions: list[np.ndarray] = field(default_factory=list, repr=False)
    observations: list[np.ndarray] = field(default_factory=list, repr=False)

    @property
    def kind(self) -> str:
        return waveglider.spec(self.env_id)["task"]

    @property
    def completed(self) -> bool:
        return self.termination == "completed"

    @property
    def time_s(self) -> float:
        """Time to the last waypoint, or the full episode when not completed."""
        return self.elapsed_s if self.completed else self.duration_s

    @property
    def metric(self) -> float:
        """The id's main metric for this episode."""
        kind = self.kind
        if kind == "WaypointV0":
            return self.waypoints_reached / self.waypoint_count
        if kind == "StationV0":
            return self.mean_distance_m
        return self.progress_m / self.duration_s


def run(
    policy: Policy,
    env_id: str,
    episodes: int,
    *,
    seed: int = HELD_OUT_SEED,
    num_threads: int | None = None,
    record: bool = False,
    progress: Callable[[int, int], None] | None = None,
    **env_kwargs: Any,
) -> list[TaskEpisode]:
    """Plays episodes ``seed`` … ``seed + episodes − 1`` of ``env_id`` with ``policy``.

    Every env plays exactly one episode (the batch's autoreset after it is ignored);
    ``record`` keeps each step's observation and action; ``progress(step, steps)`` is called
    every 50 steps.
    """
    venv = WaveGliderVectorEnv(episodes, env_id=env_id, num_threads=num_threads, **env_kwargs)
    spec = venv.task_spec
    steps = int(spec["config"]["max_episode_steps"])
    dt = float(spec["config"]["control_dt"])
    termination_names = spec["termination_names"]
    obs, info = venv.reset(seed=seed)
    seas = [{k: float(info[k][i]) for k in SEA_KEYS} for i in range(episodes)]
    count = np.array([len(w) for w in info["waypoints"]]) if "waypoints" in info else None
    totals = np.zeros((episodes, 3))
    distance_sum = np.zeros(episodes)
    played = np.zeros(episodes, dtype=int)
    reached = np.zeros(episodes, dtype=int)
    ended = np.full(episodes, "", dtype=object)
    alive = np.ones(episodes, dtype=bool)
    recorded_obs: list[list[np.ndarray]] = [[] for _ in range(episodes)]
    recorded_act: list[list[np.ndarray]] = [[] for _ in range(episodes)]
    for step in range(steps):
        actions = np.asarray(policy(obs), dtype=np.float32)
        if record:
            for i in np.flatnonzero(alive):
                recorded_obs[i].append(obs[i].copy())
                recorded_act[i].append(actions[i].copy())
        obs, rewards, terminated, truncated, infos = venv.step(actions)
        totals[alive] += np.stack([infos["progress_m"], infos["energy_j"], rewards], axis=1)[alive]
        if "distance_m" in infos:
            distance_sum[alive] += infos["distance_m"][alive]
        if "waypoint" in infos:
            reached[alive] = infos["waypoint"][alive]
        played[alive] += 1
        done = alive & (terminated | truncated)
        for i in np.flatnonzero(done & terminated):
            ended[i] = termination_names[int(infos["termination_code"][i])]
        alive &= ~done
        if progress is not None and (step + 1) % 50 == 0:
            progress(step + 1, steps)
        if not alive.any():
            break
    venv.close()
    return [
        TaskEpisode(
            env_id=env_id,
            seed=seed + i,
            sea=seas[i],
            progress_m=float(totals[i, 0]),
            energy_j=float(totals[i, 1]),
            reward=float(totals[i, 2]),
            duration_s=steps * dt,
            elapsed_s=float(played[i] * dt),
            termination=str(ended[i]),
            waypoints_reached=int(reached[i]),
            waypoint_count=int(count[i]) if count is not None else 0,
            mean_distance_m=float(distance_sum[i] / max(played[i], 1)),
            actions=recorded_act[i],
            observations=recorded_obs[i],
        )
        for i in range(episodes)
    ]


def summarize(episodes: list[TaskEpisode]) -> dict[str, Any]:
    """The main metric with its 95 % interval, energy and reward per episode, the metric per
    episode (in seed order) and, for waypoints, the completion rate and time."""
    metric, ci = mean_ci95([e.metric for e in episodes])
    out: dict[str, Any] = {
        "metric": metric,
        "ci95": ci,
        "energy_j": float(np.mean([e.energy_j for e in episodes])),
        "reward": float(np.mean([e.reward for e in episodes])),
        "faults": sum(e.termination not in ("", "completed") for e in episodes),
        "metric_per_episode": [e.metric for e in episodes],
    }
    if episodes and episodes[0].kind == "WaypointV0":
        out["completion_rate"] = float(np.mean([e.completed for e in episodes]))
        out["time_s"] = float(np.mean([e.time_s for e in episodes]))
    if episodes and episodes[0].kind == "TransitV1":
        out["mean_speed_m_s"] = metric
    return out


def better(a: dict[str, Any], b: dict[str, Any], lower_is_better: bool, waypoints: bool) -> bool:
    """Whether summary ``a`` beats ``b`` on the main metric (waypoints: then time)."""
    if waypoints and a["metric"] == b["metric"]:
        return a["time_s"] < b["time_s"]
    return a["metric"] < b["metric"] if lower_is_better else a["metric"] > b["metric"]
