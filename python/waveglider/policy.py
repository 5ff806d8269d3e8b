"""The loader of a saved run, and the main metric of an episode.

A saved run is a directory with an SB3 ``model.zip``, its ``vecnormalize.pkl`` (if the run
normalised observations) and its ``run.json`` (env id and kwargs, algorithm — ``ppo``,
``sac`` or ``ppo_lstm`` — frame stack, residual and the gains of the residual's controller,
and whether the critic read the privileged channel). :func:`load_policy` is the one loader
of a saved run: the project's evaluation harness, the RLlib evaluation and ``waveglider
replay`` all play a run through it, so a replay plays the policy the evaluation scored. It
needs only this package and stable-baselines3 (and sb3-contrib for a ``ppo_lstm`` run; a
residual run's controller is :func:`waveglider.controllers.classical_policy` with the gains
recorded in ``run.json``).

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
    privileged: bool = False
    """An asymmetric actor-critic (its critic read the privileged channel in training)."""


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
        privileged=bool(run.get("privileged", False)),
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


ALGORITHMS = ("ppo", "sac", "ppo_lstm")
"""The algorithms of a saved run (``run.json``'s ``algorithm``): SB3's PPO and SAC, and
sb3-contrib's RecurrentPPO under the RL Zoo's name for it."""


def load_model(run: RunInfo) -> Any:
    """The SB3 model of ``run`` (on the CPU): PPO, SAC or RecurrentPPO (``ppo_lstm``, from
    sb3-contrib); a privileged run's policy class is
    :class:`waveglider.asymmetric.AsymmetricActorCriticPolicy`, which the saved model names."""
    if run.algorithm not in ALGORITHMS:
        raise InvalidInputError(
            f"policy {str(run.directory)!r}: algorithm {run.algorithm!r} is not an SB3 run "
            f"(expected one of {', '.join(ALGORITHMS)})"
        )
    if run.algorithm == "ppo_lstm":
        try:
            from sb3_contrib import RecurrentPPO
        except ImportError:
            raise InvalidInputError(
                f"policy {str(run.directory)!r}: a ppo_lstm run needs sb3-contrib: "
                'pip install "waveglider[train]"'
            ) from None
        algorithm: Any = RecurrentPPO
    else:
        from stable_baselines3 import PPO, SAC

        algorithm = {"ppo": PPO, "sac": SAC}[run.algorithm]
    if run.privileged:
        import waveglider.asymmetric  # noqa: F401  (the policy class the model names)
    return algorithm.load(run.directory / "model.zip", device="cpu")


def normalize_observation(normalizer: Any, obs: Any) -> Any:
    """``obs`` (an array, or a dict of arrays) as the run's VecNormalize ``normalizer`` feeds
    it to the model: each normalised entry centred and scaled by the saved running
    statistics and clipped, in float32 (the observation as it is when the run did not
    normalise observations)."""
    if normalizer is None or not normalizer.norm_obs:
        return obs
    clip, eps = normalizer.clip_obs, normalizer.epsilon

    def scaled(x: np.ndarray, rms: Any) -> np.ndarray:
        return np.clip((x - rms.mean) / np.sqrt(rms.var + eps), -clip, clip).astype(np.float32)

    if isinstance(obs, dict):
        keys = normalizer.norm_obs_keys
        return {k: scaled(v, normalizer.obs_rms[k]) if k in keys else v for k, v in obs.items()}
    return scaled(obs, normalizer.obs_rms)


def load_policy(directory: str | Path) -> Policy:
    """The deterministic batch policy of a saved run, as its ``run.json`` describes it: the
    SB3 model (PPO, SAC or RecurrentPPO, ``ppo_lstm``) behind the run's observation
    normalisation; with a frame stack of its own when the run stacked frames (VecFrameStack's
    layout, oldest first, zeros before the first observation); for residual runs, on top of
    the controller with the gains recorded in ``run.json`` (:func:`base_controller`).

    A ``ppo_lstm`` run keeps the LSTM state of each env from call to call, starting from
    zeros with ``episode_start`` true on the first call. A stacked or recurrent policy thus
    expects to be called from each env's reset on, once per step, on the same batch of envs
    (the harness's ``run``: one episode per env), and a new set of episodes takes a new policy
    (calling it on a batch of another size is an error).

    A privileged run (an asymmetric actor-critic, :mod:`waveglider.asymmetric`) plays on the
    sensed observation alone, as every other run: the model's privileged key is fed zeros,
    which its actor never reads."""
    run = read_run(directory)
    model = load_model(run)
    normalizer = None
    norm = run.directory / "vecnormalize.pkl"
    if norm.exists():
        import pickle

        with norm.open("rb") as f:
            normalizer = pickle.load(f)
    stack = run.frame_stack
    residual = run.residual
    base = base_controller(run) if residual > 0 else None
    recurrent = run.algorithm == "ppo_lstm"
    privileged_shape = None
    if run.privileged:
        from waveglider.asymmetric import PRIVILEGED

        privileged_shape = model.observation_space[PRIVILEGED].shape
    frames: list[np.ndarray] = []
    batch: list[int] = []  # the number of envs, fixed by the first call
    lstm_state: list[Any] = [None]

    def policy(obs: np.ndarray) -> np.ndarray:
        raw = obs
        obs = np.array(obs, dtype=np.float32)  # a copy: the frames outlive the caller's array
        if not batch:
            batch.append(obs.shape[0])
        elif obs.shape[0] != batch[0] and (stack > 1 or recurrent):
            raise InvalidInputError(
                f"policy {str(run.directory)!r}: called on {obs.shape[0]} envs after "
                f"{batch[0]}; a frame-stacked or recurrent policy plays one set of episodes "
                "from their resets on: load a new policy for a new set"
            )
        if stack > 1:
            if not frames:
                frames.extend(np.zeros_like(obs) for _ in range(stack - 1))
            else:
                frames.pop(0)
            frames.append(obs)
            obs = np.concatenate(frames, axis=1)
        model_obs: Any = obs
        if privileged_shape is not None:
            zeros = np.zeros((obs.shape[0], *privileged_shape), dtype=np.float32)
            model_obs = {"observation": obs, "privileged": zeros}
        model_obs = normalize_observation(normalizer, model_obs)
        if recurrent:
            first = lstm_state[0] is None
            starts = np.full(obs.shape[0], first, dtype=bool)
            actions, lstm_state[0] = model.predict(
                model_obs, state=lstm_state[0], episode_start=starts, deterministic=True
            )
        else:
            actions, _ = model.predict(model_obs, deterministic=True)
        if base is not None:
            return residual_actions(base, residual, raw, actions)
        return actions

    return policy
