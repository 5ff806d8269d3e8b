"""``WaveGliderVecEnv``: a native stable-baselines3 ``VecEnv`` over the Rust batch.

Importing this module imports stable-baselines3 (``pip install "waveglider[sb3]"``); the rest
of the package does not need it.

>>> from waveglider.sb3 import WaveGliderVecEnv
>>> from stable_baselines3 import PPO
>>> venv = WaveGliderVecEnv(num_envs=8, seed=0)
>>> model = PPO("MlpPolicy", venv, n_steps=64, verbose=0)  # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import (
    VecEnv,
    VecEnvIndices,
    VecEnvObs,
    VecEnvStepReturn,
)

from waveglider import _core
from waveglider._options import as_actions, check_seed, reset_kwargs, task_kwargs
from waveglider.errors import InvalidInputError
from waveglider.vector import TERMINATION_NAMES


class WaveGliderVecEnv(VecEnv):
    """``num_envs`` gliders stepped in parallel in Rust, with SB3's VecEnv contract.

    Episodes end and reset in the same step (SB3's convention): the returned observation
    starts the new episode, ``infos[i]["terminal_observation"]`` holds the last one of the
    old episode and ``infos[i]["TimeLimit.truncated"]`` tells a time limit from a terminal
    state (``infos[i]["termination"]`` names the reason). Rewards are float32, dones bool.
    The per-step reward terms of every env are in :attr:`last_step_arrays` (a dict of arrays:
    ``progress_m``, ``energy_j``, ``reward_progress``, ``reward_energy``, ...), so that the
    step itself builds no Python object per env beyond SB3's info dicts. Each step returns a
    new observation array: SB3's algorithms keep the previous observation across the next
    step, so one buffer written in place would be overwritten under them
    (``WaveGliderVectorEnv(copy=False)`` offers that for loops that copy).

    ``seed(s)`` then ``reset()`` gives env i the seed s + i, as SB3's ``DummyVecEnv`` does;
    ``set_options({"amplitude": ...})`` fixes the sea for the next reset. Works under
    ``VecNormalize`` and ``VecMonitor``.

    Args:
        num_envs: number of environments.
        num_threads: threads of the batch; None uses one per core.
        seed: seed of the first reset (None: from the OS entropy).
        max_episode_steps: episode length (steps).
        **task: the remaining arguments of :class:`waveglider.WaveGliderEnv`
            (``propeller``, ``energy_weight``, ``vehicle``, ...).
    """

    def __init__(
        self,
        num_envs: int = 1,
        *,
        num_threads: int | None = None,
        seed: int | None = None,
        max_episode_steps: int = 240,
        vehicle: Any = None,
        **task: Any,
    ) -> None:
        self._task = task_kwargs(max_episode_steps=max_episode_steps, **task)
        self._batch = _core.Batch(num_envs, num_threads or 0, True, self._task, vehicle)
        low, high = self._batch.observation_bounds()
        observation_space = spaces.Box(low, high, dtype=np.float32)
        action_space = spaces.Box(-1.0, 1.0, (self._batch.action_dim,), dtype=np.float32)
        super().__init__(self._batch.num_envs, observation_space, action_space)
        self.render_mode = None
        self.metadata = {"render_modes": [], "autoreset_mode": "SameStep"}
        self.last_step_arrays: dict[str, np.ndarray] = {}
        self._actions: np.ndarray | None = None
        self._seeded = False
        if seed is not None:
            self.seed(seed)

    # -- the VecEnv protocol ------------------------------------------------------------------

    def reset(self) -> VecEnvObs:
        """Resets every env (with the seeds of ``seed()`` and options of ``set_options()``)."""
        base = self._seeds[0]
        if base is not None:
            rust_seed = check_seed(base)
        elif not self._seeded:
            rust_seed = int(np.random.SeedSequence().generate_state(1, np.uint64)[0])
        else:
            rust_seed = None
        groups = self._option_groups()
        obs = None
        for options, mask in groups:
            obs, info = self._batch.reset(rust_seed, mask=mask, **reset_kwargs(options))
        self._seeded = True
        self.reset_infos = [
            {
                "amplitude_m": float(info["amplitude_m"][i]),
                "frequency_rad_s": float(info["frequency_rad_s"][i]),
                "phase_rad": float(info["phase_rad"][i]),
            }
            for i in range(self.num_envs)
        ]
        self._reset_seeds()
        self._reset_options()
        return obs

    def _option_groups(self) -> list[tuple[dict[str, Any], list[bool] | None]]:
        """(options, mask) pairs covering every env; one pair when all options agree."""
        distinct: list[dict[str, Any]] = []
        for options in self._options:
            if options not in distinct:
                distinct.append(options)
        if len(distinct) == 1:
            return [(distinct[0], None)]
        return [(d, [o == d for o in self._options]) for d in distinct]

    def step_async(self, actions: np.ndarray) -> None:
        """Stores ``actions`` (shape (num_envs, action_dim)) for :meth:`step_wait`."""
        self._actions = as_actions(actions, (self.num_envs, *self.action_space.shape))

    def step_wait(self) -> VecEnvStepReturn:
        """Steps every env; episodes that end are reset in the same step."""
        if self._actions is None:
            raise InvalidInputError("step_wait() called without step_async()")
        obs, rewards, terminated, truncated, arrays = self._batch.step(self._actions)
        self._actions = None
        self.last_step_arrays = arrays
        dones = terminated | truncated
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(dones):
            infos[i] = {
                "terminal_observation": arrays["final_obs"][i],
                "TimeLimit.truncated": bool(truncated[i] and not terminated[i]),
                "termination": TERMINATION_NAMES[arrays["termination_code"][i]],
            }
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        """Nothing to release: the batch lives in this process."""

    def get_images(self) -> Sequence[np.ndarray | None]:
        """Rendering is per single env (``WaveGliderEnv``); the batch has no images."""
        return [None] * self.num_envs

    # -- attributes -----------------------------------------------------------------------------

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, int):
            return [indices]
        return list(indices)

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """The same value for every selected env: the envs share one configuration.

        Known attributes: ``render_mode``, ``observation_space``, ``action_space``,
        ``energy_weight``, ``spec`` (None) and the task arguments."""
        value = self._attr(attr_name)
        return [value for _ in self._indices(indices)]

    def _attr(self, name: str) -> Any:
        known = {
            "render_mode": None,
            "observation_space": self.observation_space,
            "action_space": self.action_space,
            "energy_weight": self._batch.energy_weight,
            "spec": None,
        }
        if name in known:
            return known[name]
        if name in self._task:
            return self._task[name]
        raise AttributeError(f"WaveGliderVecEnv envs have no attribute {name!r}")

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """The envs' configuration is fixed at construction: setting raises."""
        raise AttributeError(
            f"cannot set {attr_name!r}: WaveGliderVecEnv's configuration is fixed; "
            "build a new WaveGliderVecEnv with the new arguments"
        )

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **kwargs: Any
    ) -> list[Any]:
        """No per-env methods exist in the Rust batch: raises ``AttributeError``."""
        raise AttributeError(f"WaveGliderVecEnv envs have no method {method_name!r}")

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None
    ) -> list[bool]:
        """The envs are never wrapped in gymnasium wrappers."""
        return [False for _ in self._indices(indices)]

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seeds the next reset: env i gets ``seed + i``."""
        if seed is None:
            seed = int(np.random.SeedSequence().generate_state(1, np.uint32)[0])
        check_seed(seed)
        self._seeds = [seed + i for i in range(self.num_envs)]
        return self._seeds
