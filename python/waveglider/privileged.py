"""Privileged training, sensed acting: what the simulator knows and a glider does not.

An irregular-sea env built with ``privileged_info=True`` reports, in every step's and reset's
``info``, the entries ``waveglider.spec(id)``'s ``info_keys`` name ``privileged_*``: the
surface's elevation over the hull and its rate (the local wave's phase), the water's and the
current's velocity ahead and to starboard, the sea's true H_s and T_p and the mean waves'
direction relative to the heading. They never enter the observation. :class:`PrivilegedDict`
puts them beside it as a ``Dict`` observation, for an asymmetric actor-critic (the critic
reads ``"privileged"``, the actor only ``"observation"``) or a teacher to distil into a
student that sees only the sensed observation.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

PREFIX = "privileged_"


def privileged_keys(info_keys: list[str]) -> list[str]:
    """The privileged entries among an id's info keys, in their order."""
    return [k for k in info_keys if k.startswith(PREFIX)]


class PrivilegedDict(gym.ObservationWrapper):
    """``{"observation": the sensed observation, "privileged": the privileged info}``.

    The env must be built with ``privileged_info=True``; the privileged vector is read from
    the latest ``info`` (of the reset, then of each step)."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        spec = env.unwrapped.task_spec
        self.keys = privileged_keys(list(spec["info_keys"]))
        if not self.keys:
            raise ValueError(
                "PrivilegedDict needs an env built with privileged_info=True (an irregular-sea "
                f"id), got {spec['id']!r} without privileged info keys"
            )
        self.observation_space = gym.spaces.Dict(
            {
                "observation": env.observation_space,
                "privileged": gym.spaces.Box(-np.inf, np.inf, (len(self.keys),), np.float32),
            }
        )
        self._privileged = np.zeros(len(self.keys), dtype=np.float32)

    def _read(self, info: dict[str, Any]) -> None:
        self._privileged = np.array([info[k] for k in self.keys], dtype=np.float32)

    def reset(self, **kwargs: Any):
        obs, info = self.env.reset(**kwargs)
        self._read(info)
        return self.observation(obs), info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._read(info)
        return self.observation(obs), reward, terminated, truncated, info

    def observation(self, observation):
        return {"observation": observation, "privileged": self._privileged.copy()}
