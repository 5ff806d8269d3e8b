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
from waveglider._options import as_actions, check_seed, reset_options, task_kwargs
from waveglider.errors import InvalidInputError, ResetNeededError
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

    ``close()`` closes the batch (stepping afterwards raises ``ResetNeededError``).
    ``get_attr``, ``set_attr`` and ``env_method`` follow SB3's contract, one value per
    selected env: attributes are the envs' spec entries (``observation_names``, ``dt``,
    ``render_mode``, the task arguments, ...) or ones set with ``set_attr``; methods are
    ``get_state``, ``set_state`` and ``render``. With ``render_mode="rgb_array"``,
    ``get_images()`` draws each env, so ``VecVideoRecorder`` records env 0.

    Args:
        num_envs: number of environments.
        env_id: the registered id whose task the envs run.
        num_threads: threads of the batch; None uses one per core.
        kernel: ``"auto"`` (default; four envs per SIMD pack) or ``"scalar"``: the same bits
            either way (:attr:`kernel_resolved` says what runs).
        seed: seed of the first reset (None: from the OS entropy).
        max_episode_steps: episode length (steps); None: the id's default.
        render_mode: None or ``"rgb_array"``.
        **task: the remaining arguments of :class:`waveglider.WaveGliderEnv`
            (``propeller``, ``energy_weight``, ``vehicle``, ...).
    """

    def __init__(
        self,
        num_envs: int = 1,
        *,
        env_id: str = "WaveGlider-v0",
        num_threads: int | None = None,
        kernel: str = "auto",
        seed: int | None = None,
        max_episode_steps: int | None = None,
        render_mode: str | None = None,
        vehicle: Any = None,
        **task: Any,
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise InvalidInputError(f"render_mode must be 'rgb_array' or None, got {render_mode!r}")
        if max_episode_steps is not None:
            task["max_episode_steps"] = max_episode_steps
        self._task = task_kwargs(**task)
        self._batch = _core.Batch(
            num_envs, num_threads or 0, True, self._task, vehicle, env_id, kernel
        )
        self.task_spec: dict[str, Any] = self._batch.spec()
        low, high = self._batch.observation_bounds()
        observation_space = spaces.Box(low, high, dtype=np.float32)
        action_space = spaces.Box(-1.0, 1.0, (self._batch.action_dim,), dtype=np.float32)
        self._custom_attrs: list[dict[str, Any]] = [{} for _ in range(self._batch.num_envs)]
        self.render_mode = render_mode
        super().__init__(self._batch.num_envs, observation_space, action_space)
        self.render_mode = render_mode
        self.metadata = {"render_modes": ["rgb_array"], "autoreset_mode": "SameStep"}
        self._renderer = None
        self._closed = False
        self.last_step_arrays: dict[str, np.ndarray] = {}
        self._actions: np.ndarray | None = None
        self._seeded = False
        if seed is not None:
            self.seed(seed)

    @property
    def kernel(self) -> str:
        """The kernel asked for: ``"auto"`` or ``"scalar"``."""
        return self._batch.kernel

    @property
    def kernel_resolved(self) -> str:
        """What the kernel runs on this machine (``"scalar"``, ``"avx2 x4"``, ...)."""
        return self._batch.kernel_resolved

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
        self._check_open()
        names = self.task_spec["reset_options"]
        for options, mask in groups:
            obs, info = self._batch.reset(rust_seed, reset_options(options, names), mask=mask)
        self._seeded = True
        self.reset_infos = [
            {key: _item(value[i]) for key, value in info.items()} for i in range(self.num_envs)
        ]
        self._reset_seeds()
        self._reset_options()
        return obs

    def episode_infos(self) -> list[dict[str, Any]]:
        """Each env's reset info as of now, without resetting any env: its episode's sea
        draws and goals and, with ``privileged_info=True``, the ``privileged_*`` entries of
        its present state. A step reports neither for an env it autoreset (its step info,
        the privileged entries of :attr:`last_step_arrays` included, is the ended
        episode's last), so this is where the new episode's first privileged values are
        read (``waveglider.asymmetric.PrivilegedVecEnv`` does). Right after :meth:`reset`
        it equals :attr:`reset_infos`."""
        self._check_open()
        names = self.task_spec["reset_options"]
        # A reset that selects no env resets nothing and reports every env's current info.
        _, info = self._batch.reset(None, reset_options({}, names), mask=[False] * self.num_envs)
        return [{key: _item(value[i]) for key, value in info.items()} for i in range(self.num_envs)]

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
        self._check_open()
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
        """Closes the batch: stepping or resetting afterwards raises ``ResetNeededError``."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        self._closed = True

    def _check_open(self) -> None:
        if self._closed:
            raise ResetNeededError("the vector environment is closed; create a new one")

    def get_images(self) -> Sequence[np.ndarray | None]:
        """An RGB frame per env with ``render_mode="rgb_array"`` (None per env without)."""
        if self.render_mode != "rgb_array":
            return [None] * self.num_envs
        return [self._render_env(i) for i in range(self.num_envs)]

    def render(self, mode: str | None = None) -> np.ndarray | None:
        """The frame of env 0 (SB3's ``VecVideoRecorder`` records it); None without a
        render mode."""
        if self.render_mode != "rgb_array":
            return None
        return self._render_env(0)

    def _render_env(self, index: int) -> np.ndarray:
        from waveglider.render import Renderer, snapshot

        if self._renderer is None:
            self._renderer = Renderer()
        return self._renderer.frame(snapshot(self._batch, index))

    # -- attributes -----------------------------------------------------------------------------

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, int | np.integer):
            return [int(indices)]
        return [int(i) for i in indices]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """The attribute of each selected env: one set with :meth:`set_attr`, else the
        envs' shared value (``render_mode``, ``observation_space``, ``action_space``,
        ``observation_names``, ``dt``, ``spec`` (None), ``task_spec`` and the task's
        arguments as configured)."""
        return [self._attr(i, attr_name) for i in self._indices(indices)]

    def _attr(self, index: int, name: str) -> Any:
        if name in self._custom_attrs[index]:
            return self._custom_attrs[index][name]
        known = {
            "render_mode": self.render_mode,
            "observation_space": self.observation_space,
            "action_space": self.action_space,
            "observation_names": [e["name"] for e in self.task_spec["observation"]],
            "dt": self._batch.control_dt,
            "energy_weight": self._batch.energy_weight,
            "spec": None,
            "task_spec": self.task_spec,
        }
        if name in known:
            return known[name]
        if name in self.task_spec["config"]:
            return self.task_spec["config"][name]
        raise AttributeError(f"WaveGliderVecEnv envs have no attribute {name!r}")

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Sets an attribute on each selected env (read back by :meth:`get_attr`). The
        task's configuration is fixed at construction: setting one of its arguments or
        spaces raises ``AttributeError``."""
        fixed = {"observation_space", "action_space", "render_mode", "spec", "task_spec"}
        if attr_name in fixed or attr_name in self.task_spec["config"]:
            raise AttributeError(
                f"cannot set {attr_name!r}: the envs' configuration is fixed; "
                "build a new WaveGliderVecEnv with the new arguments"
            )
        for i in self._indices(indices):
            self._custom_attrs[i][attr_name] = value

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **kwargs: Any
    ) -> list[Any]:
        """Calls a method of each selected env, returning one result per env: ``get_state()``
        (the env's full state), ``set_state(state)`` (restores it) or ``render()`` (an RGB
        frame)."""
        methods = {
            "get_state": lambda i: self._batch.get_state(i),
            "set_state": lambda i: self._batch.set_state(i, *method_args, **kwargs),
            "render": lambda i: self._render_env(i),
        }
        if method_name not in methods:
            raise AttributeError(
                f"WaveGliderVecEnv envs have no method {method_name!r}; they have {sorted(methods)}"
            )
        return [methods[method_name](i) for i in self._indices(indices)]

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


def _item(value: Any) -> Any:
    """A numpy scalar as a Python number (other values as they are)."""
    return value.item() if isinstance(value, np.generic) else value
