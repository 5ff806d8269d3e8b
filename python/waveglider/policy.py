"""The loader of a saved run, and the main metric of an episode.

A saved run is a directory with an SB3 ``model.zip``, its ``vecnormalize.pkl`` (if the run
normalised observations) and its ``run.json`` (env id and kwargs, algorithm, frame stack,
residual and the gains of the residual's controller). :func:`load_policy` is the one loader
of a saved run: the project's evaluation harness, the RLlib evaluation and ``waveglider
replay`` all play a run through it, so a replay plays the policy the evaluation scored. It
needs only this package and stable-baselines3 (a residual run's controller is
:func:`waveglider.controllers.classical_policy` with the gains recorded in ``run.json``).

:func:`episode_metric` is the main metric of an episode as the core's spec names it
(``waveglider.spec(env_id)["metric"]``), shared by the harness and the replay.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from waveglider.errors import InvalidInputError

Policy = Callable[[np.ndarray], np.ndarray]
"""A batch policy: observations (n, obs_dim) → actions (n, action_dim) in [−1, 1]."""

SPEED_METRIC = "mean speed made good (m/s)"
WAYPOINT_METRIC = "waypoints reached (fraction)"
STATION_METRIC = "mean distance from the station (m)"
RETURN_METRIC = "episode return"
"""The fast ids' main metric: the sum of the episode's rewards (what the reward optimizes)."""


def episode_metric(
    metric: str,
    *,
    progress_m: float,
    duration_s: float,
    waypoints_reached: int = 0,
    waypoint_count: int = 0,
    mean_distance_m: float = 0.0,
    episode_return: float | None = None,
) -> float:
    """An episode's value of ``metric`` (``waveglider.spec(env_id)["metric"]``): the speed
    made good against the waves over the whole episode time (progress / duration), the
    fraction of waypoints reached, the mean distance from the station, or (the fast ids)
    the episode's return, which must then be given."""
    if metric == RETURN_METRIC:
        if episode_return is None:
            raise InvalidInputError(f"metric {metric!r} needs episode_return, got None")
        return episode_return
    if metric == SPEED_METRIC:
        return progress_m / duration_s
    if metric == WAYPOINT_METRIC:
        return waypoints_reached / waypoint_count
    if metric == STATION_METRIC:
        return mean_distance_m
    raise InvalidInputError(f"unknown metric {metric!r}")


class EnvMismatchError(InvalidInputError):
    """An env id that is not the one the policy's run trained on (a ``ValueError``)."""

    def __init__(self, argument: str, expected: str, received: str, run: str | Path) -> None:
        super().__init__(
            f"{argument} {received!r} does not match the policy: {str(run)!r} was trained on "
            f"{expected!r} (its run.json); pass {argument} {expected} or leave it out"
        )
        self.argument = argument
        self.expected = expected
        self.received = received


@dataclass(frozen=True)
class RunInfo:
    """What a saved run's ``run.json`` says the model is (defaults when it has none)."""

    directory: Path
    env_id: str | None
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    algorithm: str = "ppo"
    frame_stack: int = 1
    residual: float = 0.0
    residual_base_gains: dict[str, Any] | None = None


def read_run(directory: str | Path) -> RunInfo:
    """The run of ``directory`` (``model.zip`` required, ``run.json`` read when present)."""
    directory = Path(directory)
    if not (directory / "model.zip").exists():
        raise InvalidInputError(f"policy: no model.zip in {str(directory)!r}")
    path = directory / "run.json"
    run = json.loads(path.read_text()) if path.exists() else {}
    default = "sac" if directory.name.startswith("sac") else "ppo"
    return RunInfo(
        directory=directory,
        env_id=run.get("env_id"),
        env_kwargs=dict(run.get("env_kwargs") or {}),
        algorithm=str(run.get("algorithm", default)).lower(),
        frame_stack=int(run.get("frame_stack", 1)),
        residual=float(run.get("residual", 0.0)),
        residual_base_gains=run.get("residual_base_gains"),
    )


def residual_actions(base: Policy, scale: float, obs: np.ndarray, actions: Any) -> np.ndarray:
    """The residual policy's action: the controller's plus ``scale`` × the learned one."""
    return np.clip(base(obs) + scale * np.asarray(actions), -1.0, 1.0).astype(np.float32)


def base_controller(run: RunInfo) -> Policy:
    """The classical controller a residual run learned a correction of: its id's controller
    (:func:`waveglider.controllers.classical_policy`) with the gains its ``run.json``
    recorded."""
    from waveglider.controllers import classical_policy

    if run.env_id is None or not run.residual_base_gains:
        raise InvalidInputError(
            f"policy {str(run.directory)!r}: a residual run (residual {run.residual}) needs "
            "its env_id and residual_base_gains in run.json"
        )
    return classical_policy(run.env_id, run.residual_base_gains)


def load_policy(directory: str | Path) -> Policy:
    """The deterministic batch policy of a saved run, as its ``run.json`` describes it: the
    SB3 model (PPO or SAC) behind the run's observation normalisation; with a frame stack of
    its own when the run stacked frames (VecFrameStack's layout, oldest first, zeros before
    the first observation: the policy then expects to be called from each env's reset on,
    once per step, and a new set of episodes takes a new policy); for residual runs, on top
    of the controller with the gains recorded in ``run.json`` (:func:`base_controller`)."""
    from stable_baselines3 import PPO, SAC

    run = read_run(directory)
    if run.algorithm not in ("ppo", "sac"):
        raise InvalidInputError(
            f"policy {str(run.directory)!r}: algorithm {run.algorithm!r} is not an SB3 run"
        )
    model = {"ppo": PPO, "sac": SAC}[run.algorithm].load(run.directory / "model.zip", device="cpu")
    normalizer = None
    norm = run.directory / "vecnormalize.pkl"
    if norm.exists():
        import pickle

        with norm.open("rb") as f:
            normalizer = pickle.load(f)
    stack = run.frame_stack
    residual = run.residual
    base = base_controller(run) if residual > 0 else None
    frames: list[np.ndarray] = []

    def policy(obs: np.ndarray) -> np.ndarray:
        raw = obs
        if stack > 1:
            if not frames:
                frames.extend(np.zeros_like(obs) for _ in range(stack - 1))
            else:
                frames.pop(0)
            frames.append(np.asarray(obs, dtype=np.float32))
            obs = np.concatenate(frames, axis=1)
        if normalizer is not None:
            mean, var = normalizer.obs_rms.mean, normalizer.obs_rms.var
            clip, eps = normalizer.clip_obs, normalizer.epsilon
            obs = np.clip((obs - mean) / np.sqrt(var + eps), -clip, clip)
        actions, _ = model.predict(np.asarray(obs).astype(np.float32), deterministic=True)
        if base is not None:
            return residual_actions(base, residual, raw, actions)
        return actions

    return policy
