"""The evaluation harness of every id: a policy over seeded episodes, stepped in one Rust
batch, scored on the id's main metric.

A *policy* maps a batch of observations (num_envs, obs_dim) to actions in [−1, 1]; learned
and classical policies go through :func:`run`, so their numbers compare. Learned runs are
loaded by :func:`load_policy` (``waveglider.policy.load_policy``, the loader the replay and
RLlib evaluation use too).

The main metric of an episode is the one the core's spec names
(``waveglider.spec(env_id)["metric"]``, computed by ``waveglider.policy.episode_metric``):

- ``mean speed made good (m/s)`` (the v0 and transit ids): progress against the waves over
  the whole episode time;
- ``waypoints reached (fraction)``: ties are broken by ``time_s``, the time to the last
  waypoint (the episode's length when not completed);
- ``mean distance from the station (m)``: lower is better;
- ``episode return`` (the fast ids): the sum of the rewards, what the learners optimise.

Held-out sets are data (:data:`HELD_OUT`, one :class:`HeldOut` per id). Every set's episodes
have the seeds ``EPISODE_SEED`` + 0 … n − 1 (900 000 …):

- the v0 ids, whose sea is a reset option, split their episodes over six sea states drawn
  from the training ranges with a seed of their own (``SEA_STATE_SEED``, 20 261 212),
  4 episodes each: env ``s * 4 + e`` plays episode e of sea s;
- the other ids draw their sea (JONSWAP Hs, Tp, direction, spreading, current) and their
  goals per episode from its seed: 32 transit, 16 waypoint and 16 station episodes on the
  first ids, 256 transit, 64 waypoint and 64 station episodes on the fast ids.

Tuning of the classical controllers uses episode seeds ``TUNING_SEED`` + 0 … (400 000 …),
the choice of a run's checkpoint (:mod:`train.selection`) ``VALIDATION_SEED`` + 0 …
(600 000 …); training uses the SB3 VecEnv seeded with the run's seed (0 …), whose later episodes continue
from those seeds' streams — far from the three sets above.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import waveglider
from waveglider.controllers import task_kind
from waveglider.policy import SPEED_METRIC, episode_metric, load_policy
from waveglider.vector import WaveGliderVectorEnv

__all__ = ["load_policy"]  # re-exported: the one loader of a saved run

Policy = Callable[[np.ndarray], np.ndarray]

EPISODE_SEED = 900_000
"""First seed of the held-out episodes (every id)."""

TUNING_SEED = 400_000
"""First seed of the episodes the classical controllers are tuned on."""

VALIDATION_SEED = 600_000
"""First seed of the episodes a run's checkpoint is chosen on (:mod:`train.selection`)."""

SEA_STATE_SEED = 20_261_212
"""Seed of the v0 ids' held-out sea states (training draws its seas from the env's seeds)."""

SEA_INFO_KEYS = (
    "amplitude_m",
    "frequency_rad_s",
    "phase_rad",
    "significant_height_m",
    "peak_period_s",
    "direction_deg",
    "spreading_s",
    "current_speed_m_s",
    "current_direction_deg",
)
"""The per-episode sea draws recorded with each episode (those of the reset info's keys)."""


def held_out_sea_states(count: int = 6, seed: int = SEA_STATE_SEED) -> list[dict[str, float]]:
    """``count`` v0 sea states drawn from the training ranges with a seed of their own
    (``seed`` gives another set from the same ranges, e.g. for tuning)."""
    rng = np.random.default_rng(seed)
    return [
        {
            "amplitude_m": round(float(rng.uniform(0.15, 0.30)), 3),
            "frequency_rad_s": round(float(rng.uniform(1.5, 3.0)), 3),
        }
        for _ in range(count)
    ]


@dataclass(frozen=True)
class HeldOut:
    """An id's held-out set: episode seeds ``seed`` … and, where the sea is a reset option
    (the v0 ids), the sea states the episodes are split over."""

    episodes: int
    """Episodes in all, or per sea state when there are sea states."""
    seed: int = EPISODE_SEED
    sea_states: int = 0
    """How many sea states (0: the episodes draw their own sea from their seed)."""
    sea_seed: int = SEA_STATE_SEED

    def seas(self) -> list[dict[str, float]] | None:
        """The reset's sea states (amplitude, frequency), or None."""
        return held_out_sea_states(self.sea_states, self.sea_seed) if self.sea_states else None

    def describe(self, episodes: int | None = None) -> str:
        """The set in words, as ``summary.json`` records it."""
        n = episodes or self.episodes
        if self.sea_states:
            return f"{self.sea_states} sea states × {n} episodes (train.harness)"
        return f"seeds {self.seed}–{self.seed + n - 1}"


V0_HELD_OUT = HeldOut(episodes=4, sea_states=6)

HELD_OUT: dict[str, HeldOut] = {
    "WaveGliderWings-v0": V0_HELD_OUT,
    "WaveGlider-v0": V0_HELD_OUT,
    "WaveGliderWings-v1": HeldOut(32),
    "WaveGlider-v1": HeldOut(32),
    "WaveGliderWaypoint-v0": HeldOut(16),
    "WaveGliderStation-v0": HeldOut(16),
    # The fast ids: sets large enough for a paired interval to resolve a 10 % difference.
    "WaveGliderWings-v2": HeldOut(256),
    "WaveGlider-v2": HeldOut(256),
    "WaveGliderWaypoint-v1": HeldOut(64),
    "WaveGliderStation-v1": HeldOut(64),
    # The tethered glider's ids, as large (its episodes cost about 1.7× per step).
    "WaveGliderTethered-v0": HeldOut(256),
    "WaveGliderTetheredWaypoint-v0": HeldOut(64),
    "WaveGliderTetheredStation-v0": HeldOut(64),
}
"""The held-out set of each id."""

DEFAULT_HELD_OUT = HeldOut(16)
"""The held-out set of an id not in :data:`HELD_OUT` (seeds 900 000 … 900 015)."""


def held_out(env_id: str) -> HeldOut:
    """``env_id``'s held-out set."""
    return HELD_OUT.get(env_id, DEFAULT_HELD_OUT)


@dataclass
class Episode:
    """One evaluation episode."""

    env_id: str
    seed: int
    sea: dict[str, float]
    """The episode's sea draws (reset info: amplitude, frequency, phase for v0; Hs, Tp,
    direction, spreading and current for the others)."""
    sea_index: int | None
    """Which of the run's sea states (None when the episode drew its own sea)."""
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
        """The task's kind (``"Transit"``, ``"Waypoint"``, ``"Station"``, ``"Upwave"``)."""
        return task_kind(self.env_id)

    @property
    def metric_name(self) -> str:
        return waveglider.spec(self.env_id)["metric"]

    @property
    def completed(self) -> bool:
        return self.termination == "completed"

    @property
    def time_s(self) -> float:
        """Time to the last waypoint, or the full episode when not completed."""
        return self.elapsed_s if self.completed else self.duration_s

    @property
    def speed_m_s(self) -> float:
        """Mean speed made good against the waves over the whole episode (m/s)."""
        return self.progress_m / self.duration_s

    @property
    def metric(self) -> float:
        """The id's main metric for this episode."""
        return episode_metric(
            self.metric_name,
            progress_m=self.progress_m,
            duration_s=self.duration_s,
            waypoints_reached=self.waypoints_reached,
            waypoint_count=self.waypoint_count,
            mean_distance_m=self.mean_distance_m,
            episode_return=self.reward,
        )


def run(
    policy: Policy,
    env_id: str,
    episodes: int,
    *,
    seed: int = EPISODE_SEED,
    seas: list[dict[str, float]] | None = None,
    num_threads: int | None = None,
    record: bool = False,
    progress: Callable[[int, int], None] | None = None,
    **env_kwargs: Any,
) -> list[Episode]:
    """Plays ``episodes`` episodes of ``env_id`` with ``policy`` — per sea state of ``seas``
    (``amplitude_m``, ``frequency_rad_s``: the v0 ids' reset options) when given — seeded
    ``seed`` … ``seed + n − 1`` in env order.

    With ``seas``, env ``s * episodes + e`` plays episode e of sea s. Every env plays exactly
    one episode (the batch's autoreset after it is ignored); ``record`` keeps each step's
    observation and action; ``progress(step, steps)`` is called every 50 steps.
    """
    n = episodes * (len(seas) if seas is not None else 1)
    venv = WaveGliderVectorEnv(n, env_id=env_id, num_threads=num_threads, **env_kwargs)
    spec = venv.task_spec
    steps = int(spec["config"]["max_episode_steps"])
    dt = float(spec["config"]["control_dt"])
    termination_names = spec["termination_names"]
    if seas is None:
        obs, info = venv.reset(seed=seed)
        sea_index = [None] * n
    else:
        obs, info = None, {}
        for s, state in enumerate(seas):
            mask = np.zeros(n, dtype=bool)
            mask[s * episodes : (s + 1) * episodes] = True
            obs_s, info_s = venv.reset(
                seed=seed,
                options={
                    "reset_mask": mask,
                    "amplitude": state["amplitude_m"],
                    "frequency": state["frequency_rad_s"],
                },
            )
            if obs is None:
                obs = np.zeros_like(obs_s)
                info = {k: np.array(v, copy=True) for k, v in info_s.items() if k in SEA_INFO_KEYS}
            obs[mask] = obs_s[mask]
            for k in info:
                info[k][mask] = info_s[k][mask]
        sea_index = [i // episodes for i in range(n)]
    bind = getattr(policy, "bind", None)
    if bind is not None:
        # A policy that reads the envs' states (the planner, waveglider.planning).
        bind(venv)
    sea_keys = [k for k in SEA_INFO_KEYS if k in info]
    sea_draws = [{k: float(info[k][i]) for k in sea_keys} for i in range(n)]
    count = np.array([len(w) for w in info["waypoints"]]) if "waypoints" in info else None
    totals = np.zeros((n, 3))
    distance_sum = np.zeros(n)
    played = np.zeros(n, dtype=int)
    reached = np.zeros(n, dtype=int)
    ended = np.full(n, "", dtype=object)
    alive = np.ones(n, dtype=bool)
    recorded_obs: list[list[np.ndarray]] = [[] for _ in range(n)]
    recorded_act: list[list[np.ndarray]] = [[] for _ in range(n)]
    for step in range(steps):
        actions = np.asarray(policy(obs), dtype=np.float32)
        if record:
            for i in np.flatnonzero(alive):
                recorded_obs[i].append(obs[i].copy())
                recorded_act[i].append(actions[i].copy())
        obs, rewards, terminated, truncated, infos = venv.step(actions)
        # A terminated episode keeps what it achieved (its env would autoreset next step).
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
        Episode(
            env_id=env_id,
            seed=seed + i,
            sea=sea_draws[i],
            sea_index=sea_index[i],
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
        for i in range(n)
    ]


def run_held_out(
    policy: Policy, env_id: str, episodes: int | None = None, **kwargs: Any
) -> list[Episode]:
    """:func:`run` on ``env_id``'s held-out set (``episodes``: per sea state for the v0 ids,
    in all for the others; default the set's own)."""
    h = held_out(env_id)
    return run(policy, env_id, episodes or h.episodes, seed=h.seed, seas=h.seas(), **kwargs)


def mean_ci95(values: list[float]) -> tuple[float, list[float]]:
    """Mean and a 95 % normal-approximation interval (mean ± 1.96 s/√n)."""
    x = np.asarray(values, dtype=float)
    mean = float(x.mean())
    half = 1.96 * float(x.std(ddof=1)) / math.sqrt(len(x)) if len(x) > 1 else 0.0
    return mean, [mean - half, mean + half]


def paired(a: list[float], b: list[float], lower_is_better: bool = False) -> dict[str, Any]:
    """Policy a against policy b on the same episodes (the same held-out seeds, in order):
    the per-episode difference d = a − b (b − a when lower is better, so positive favours
    a), its mean, the Student-t 95 % interval of that mean (mean ± t₀.₉₇₅,ₙ₋₁ s/√n), the
    relative gain mean(d) / |mean(b)| with its interval, and n. Pairing removes what the
    episodes share (the sea, the course), so the interval is far narrower than the two
    policies' intervals side by side."""
    from scipy import stats

    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.shape != y.shape or x.ndim != 1 or len(x) < 2:
        raise ValueError(
            f"paired needs two equal-length sequences of at least 2 episodes, got {len(x)} "
            f"and {len(y)}"
        )
    d = (y - x) if lower_is_better else (x - y)
    mean = float(d.mean())
    half = float(stats.t.ppf(0.975, len(d) - 1)) * float(d.std(ddof=1)) / math.sqrt(len(d))
    scale = abs(float(y.mean()))
    relative = (lambda v: v / scale) if scale > 0 else (lambda v: None)
    return {
        "n": len(d),
        "mean_difference": mean,
        "ci95": [mean - half, mean + half],
        "relative_gain": relative(mean),
        "relative_ci95": [relative(mean - half), relative(mean + half)],
        "significant": bool(mean - half > 0 or mean + half < 0),
    }


def summarize(episodes: list[Episode]) -> dict[str, Any]:
    """The main metric with its 95 % interval, energy and reward per episode, the faults, the
    metric per episode (in seed order); for waypoints the completion rate and time; for a
    speed metric ``mean_speed_m_s``, and per sea state ``speed_per_sea_m_s`` when the
    episodes were split over sea states."""
    metric, ci = mean_ci95([e.metric for e in episodes])
    out: dict[str, Any] = {
        "metric": metric,
        "ci95": ci,
        "energy_j": float(np.mean([e.energy_j for e in episodes])),
        "reward": float(np.mean([e.reward for e in episodes])),
        "faults": sum(e.termination not in ("", "completed") for e in episodes),
        "metric_per_episode": [e.metric for e in episodes],
    }
    if episodes and episodes[0].kind == "Waypoint":
        out["completion_rate"] = float(np.mean([e.completed for e in episodes]))
        out["time_s"] = float(np.mean([e.time_s for e in episodes]))
    if episodes and episodes[0].metric_name == SPEED_METRIC:
        out["mean_speed_m_s"] = metric
    if episodes and episodes[0].sea_index is not None:
        seas = sorted({e.sea_index for e in episodes})
        out["speed_per_sea_m_s"] = [
            float(np.mean([e.speed_m_s for e in episodes if e.sea_index == s])) for s in seas
        ]
    return out


SEA_SUMMARY_KEYS = ("mean_speed_m_s", "ci95", "energy_j", "reward", "speed_per_sea_m_s")


def sea_summary(episodes: list[Episode]) -> dict[str, Any]:
    """The v0 ids' summary (``summary.json["policies"]``, ``controllers.json``): mean speed
    with its 95 % interval, energy and reward per episode, and the speed per sea state."""
    s = summarize(episodes)
    return {k: s[k] for k in SEA_SUMMARY_KEYS}


def better(a: dict[str, Any], b: dict[str, Any], lower_is_better: bool, waypoints: bool) -> bool:
    """Whether summary ``a`` beats ``b`` on the main metric (waypoints: then time)."""
    if waypoints and a["metric"] == b["metric"]:
        return a["time_s"] < b["time_s"]
    return a["metric"] < b["metric"] if lower_is_better else a["metric"] > b["metric"]


def constant_policy(action: list[float] | np.ndarray) -> Policy:
    """A policy that always plays ``action``."""
    fixed = np.asarray(action, dtype=np.float32)

    def policy(obs: np.ndarray) -> np.ndarray:
        return np.broadcast_to(fixed, (obs.shape[0], fixed.shape[0]))

    return policy


def limit_action(limit_deg: float, limit_max_deg: float = 70.0) -> float:
    """The action entry commanding a stop angle of ``limit_deg`` (v0 ids)."""
    return 2.0 * limit_deg / limit_max_deg - 1.0


def thrust_action(thrust_n: float, max_thrust_n: float = 2.0) -> float:
    """The action entry commanding a thrust of ``thrust_n`` (v0 ids)."""
    return 2.0 * thrust_n / max_thrust_n - 1.0
