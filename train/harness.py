"""The evaluation harness: a policy against held-out sea states, N seeded episodes each,
stepped in one Rust batch.

A *policy* maps a batch of observations (num_envs, 22) to actions (num_envs, action_dim).
Every policy, learned or fixed, goes through :func:`evaluate`, so their numbers compare.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from waveglider.vector import WaveGliderVectorEnv

Policy = Callable[[np.ndarray], np.ndarray]

HELD_OUT_SEED = 20_261_212
"""Seed of the held-out sea states (training draws its seas from the env's own seeds)."""

EPISODE_SEED_BASE = 900_000
"""Episode seeds of the evaluation (start noise and phase); training uses small seeds."""


def held_out_sea_states(count: int = 6, seed: int = HELD_OUT_SEED) -> list[dict[str, float]]:
    """``count`` sea states drawn from the training ranges with a seed of their own
    (``seed`` gives another set from the same ranges, e.g. for tuning)."""
    rng = np.random.default_rng(seed)
    return [
        {
            "amplitude_m": round(float(rng.uniform(0.15, 0.30)), 3),
            "frequency_rad_s": round(float(rng.uniform(1.5, 3.0)), 3),
        }
        for _ in range(count)
    ]


@dataclass
class EpisodeStats:
    """One evaluation episode."""

    sea_index: int
    amplitude_m: float
    frequency_rad_s: float
    phase_rad: float
    progress_m: float
    energy_j: float
    reward: float
    duration_s: float
    actions: list[np.ndarray] = field(default_factory=list, repr=False)
    phases: list[float] = field(default_factory=list, repr=False)

    @property
    def speed_m_s(self) -> float:
        """Mean countercurrent speed (m/s): progress against the waves over the episode."""
        return self.progress_m / self.duration_s


def mean_ci95(values: list[float]) -> tuple[float, list[float]]:
    """Mean and a 95 % normal-approximation interval (mean ± 1.96 s/√n)."""
    x = np.asarray(values, dtype=float)
    mean = float(x.mean())
    half = 1.96 * float(x.std(ddof=1)) / math.sqrt(len(x)) if len(x) > 1 else 0.0
    return mean, [mean - half, mean + half]


def evaluate(
    policy: Policy,
    sea_states: list[dict[str, float]],
    episodes: int,
    *,
    propeller: bool,
    max_episode_steps: int = 240,
    control_dt: float = 0.25,
    record_actions: bool = False,
    num_threads: int | None = None,
    seed: int = EPISODE_SEED_BASE,
    **env_kwargs: Any,
) -> list[EpisodeStats]:
    """Runs ``episodes`` full episodes of ``policy`` in each sea state; returns them all.

    Env ``s * episodes + e`` plays episode e of sea s, seeded ``seed`` (default
    ``EPISODE_SEED_BASE``) + its index, so every policy meets the same start noise and wave
    phases.
    """
    n = len(sea_states) * episodes
    venv = WaveGliderVectorEnv(
        n,
        num_threads=num_threads,
        propeller=propeller,
        max_episode_steps=max_episode_steps,
        control_dt=control_dt,
        **env_kwargs,
    )
    obs = np.zeros((n, 22), np.float32)
    sea = np.zeros((n, 3))
    for s, state in enumerate(sea_states):
        mask = np.zeros(n, dtype=bool)
        mask[s * episodes : (s + 1) * episodes] = True
        obs_s, info = venv.reset(
            seed=seed,
            options={
                "reset_mask": mask,
                "amplitude": state["amplitude_m"],
                "frequency": state["frequency_rad_s"],
            },
        )
        obs[mask] = obs_s[mask]
        sea[mask] = np.stack(
            [info["amplitude_m"], info["frequency_rad_s"], info["phase_rad"]], axis=1
        )[mask]
    totals = np.zeros((n, 3))
    alive = np.ones(n, dtype=bool)
    recorded: list[list[np.ndarray]] = [[] for _ in range(n)]
    phases: list[list[float]] = [[] for _ in range(n)]
    for _ in range(max_episode_steps):
        actions = np.asarray(policy(obs), dtype=np.float32)
        if record_actions:
            phase = np.arctan2(obs[:, 18], obs[:, 19])
            for i in range(n):
                recorded[i].append(actions[i].copy())
                phases[i].append(float(phase[i]))
        obs, rewards, terminated, truncated, infos = venv.step(actions)
        step = np.stack([infos["progress_m"], infos["energy_j"], rewards], axis=1)
        # A terminated episode keeps what it achieved (its env would autoreset next step).
        totals[alive] += step[alive]
        alive &= ~(terminated | truncated)
    return [
        EpisodeStats(
            sea_index=i // episodes,
            amplitude_m=float(sea[i, 0]),
            frequency_rad_s=float(sea[i, 1]),
            phase_rad=float(sea[i, 2]),
            progress_m=float(totals[i, 0]),
            energy_j=float(totals[i, 1]),
            reward=float(totals[i, 2]),
            duration_s=max_episode_steps * control_dt,
            actions=recorded[i],
            phases=phases[i],
        )
        for i in range(n)
    ]


def summarize(stats: list[EpisodeStats]) -> dict[str, Any]:
    """Mean speed with its 95 % interval, energy and reward per episode, and per sea state."""
    speed, ci = mean_ci95([e.speed_m_s for e in stats])
    seas = sorted({e.sea_index for e in stats})
    return {
        "mean_speed_m_s": speed,
        "ci95": ci,
        "energy_j": float(np.mean([e.energy_j for e in stats])),
        "reward": float(np.mean([e.reward for e in stats])),
        "speed_per_sea_m_s": [
            float(np.mean([e.speed_m_s for e in stats if e.sea_index == s])) for s in seas
        ],
    }


def constant_policy(action: list[float] | np.ndarray) -> Policy:
    """A policy that always plays ``action``."""
    fixed = np.asarray(action, dtype=np.float32)

    def policy(obs: np.ndarray) -> np.ndarray:
        return np.broadcast_to(fixed, (obs.shape[0], fixed.shape[0]))

    return policy


def limit_action(limit_deg: float, limit_max_deg: float = 70.0) -> float:
    """The action entry commanding a stop angle of ``limit_deg``."""
    return 2.0 * limit_deg / limit_max_deg - 1.0


def thrust_action(thrust_n: float, max_thrust_n: float = 2.0) -> float:
    """The action entry commanding a thrust of ``thrust_n``."""
    return 2.0 * thrust_n / max_thrust_n - 1.0
