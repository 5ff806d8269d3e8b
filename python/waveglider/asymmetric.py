"""An asymmetric actor-critic for PPO: the critic reads the privileged channel, the actor
only the sensed observation.

An irregular-sea id built with ``privileged_info=True`` reports what the simulator knows and a
glider does not (:mod:`waveglider.privileged`: the local wave's elevation and rate, the water's
and the current's velocity, the sea's true H_s, T_p and direction). Training may use it where
it helps and deployment cannot: in the value function, which only shapes the advantages.

- :class:`PrivilegedVecEnv` turns the native :class:`waveglider.sb3.WaveGliderVecEnv` into a
  ``Dict`` observation ``{"observation": sensed, "privileged": privileged}``;
- :class:`AsymmetricActorCriticPolicy` is SB3's ``MultiInputActorCriticPolicy`` with separate
  feature extractors whose actor extractor (:class:`SensedExtractor`) reads the
  ``"observation"`` key alone: the actor's network has no input for the privileged values, so
  the deployed action cannot depend on them, and a saved model plays on the sensed
  observation with any values (zeros) in the privileged key.

The module lives in the package, not in the training code, because a saved model names its
policy class by module: :func:`waveglider.policy.load_policy` (the harness, ``waveglider
replay``) loads such a run with this package and stable-baselines3 alone. Importing it imports
stable-baselines3 (``pip install "waveglider[sb3]"``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import MultiInputActorCriticPolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, MlpExtractor
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper
from stable_baselines3.common.vec_env.base_vec_env import VecEnvObs, VecEnvStepReturn

from waveglider.errors import InvalidInputError
from waveglider.privileged import privileged_keys

OBSERVATION = "observation"
"""The key of the sensed observation (what the glider measures; the actor's input)."""
PRIVILEGED = "privileged"
"""The key of the privileged vector (the critic's extra input)."""


def privileged_space(size: int) -> spaces.Box:
    """The privileged vector's space (unbounded: the entries are physical values)."""
    return spaces.Box(-np.inf, np.inf, (size,), np.float32)


class PrivilegedVecEnv(VecEnvWrapper):
    """``{"observation": the sensed observation, "privileged": the privileged info}`` over a
    :class:`~waveglider.sb3.WaveGliderVecEnv` built with ``privileged_info=True`` (directly,
    or under wrappers of array observations such as the residual-learning one, which must
    therefore sit below this one).

    The privileged vector is the ``privileged_*`` entries of the id's info keys, in their
    order, read from the reset infos on :meth:`reset` and from the step's
    ``last_step_arrays`` on each step. The Rust batch resets an env whose episode ends in the
    same step, and that step's info — its privileged entries included — is the ended
    episode's last: it goes with ``infos[i]["terminal_observation"]`` (made a ``Dict`` of the
    same keys, so PPO's bootstrap of a truncated episode values the right state), and the new
    episode's first privileged vector, which the step does not report, is read from the
    batch's current reset infos (``WaveGliderVecEnv.episode_infos``, which resets nothing).
    Every observation is thus paired with the privileged vector of its own state.
    """

    def __init__(self, venv: VecEnv) -> None:
        native = venv.unwrapped
        spec = getattr(native, "task_spec", None)
        if spec is None or not hasattr(native, "episode_infos"):
            raise InvalidInputError(
                "PrivilegedVecEnv wraps a waveglider.sb3.WaveGliderVecEnv (or wrappers of one), "
                f"got {type(native).__name__}"
            )
        self.keys = privileged_keys(list(spec["info_keys"]))
        if not self.keys:
            raise InvalidInputError(
                "PrivilegedVecEnv needs a WaveGliderVecEnv built with privileged_info=True (an "
                f"irregular-sea id), got {spec['id']!r} without privileged info keys"
            )
        if not isinstance(venv.observation_space, spaces.Box):
            raise InvalidInputError(
                "PrivilegedVecEnv needs array observations below it, got "
                f"{type(venv.observation_space).__name__}"
            )
        space = spaces.Dict(
            {OBSERVATION: venv.observation_space, PRIVILEGED: privileged_space(len(self.keys))}
        )
        super().__init__(venv, observation_space=space)
        self.native = native

    def _from_infos(self, infos: list[dict[str, Any]]) -> np.ndarray:
        return np.array([[info[k] for k in self.keys] for info in infos], dtype=np.float32)

    def reset(self) -> VecEnvObs:
        obs = self.venv.reset()
        self.reset_infos = self.native.reset_infos
        return {OBSERVATION: obs, PRIVILEGED: self._from_infos(self.native.reset_infos)}

    def step_wait(self) -> VecEnvStepReturn:
        obs, rewards, dones, infos = self.venv.step_wait()
        arrays = self.native.last_step_arrays
        privileged = np.stack([arrays[k] for k in self.keys], axis=1).astype(np.float32)
        ended = np.flatnonzero(dones)
        if len(ended):
            for i in ended:
                if "terminal_observation" in infos[i]:
                    infos[i]["terminal_observation"] = {
                        OBSERVATION: infos[i]["terminal_observation"],
                        PRIVILEGED: privileged[i].copy(),
                    }
            fresh = self._from_infos(self.native.episode_infos())
            privileged[ended] = fresh[ended]
        return {OBSERVATION: obs, PRIVILEGED: privileged}, rewards, dones, infos


class SensedExtractor(BaseFeaturesExtractor):
    """The actor's features: the ``"observation"`` entry of the ``Dict`` observation,
    flattened; the ``"privileged"`` entry is never read. Its :attr:`observation_space` is
    the sensed space alone."""

    def __init__(self, observation_space: spaces.Dict) -> None:
        sensed = observation_space[OBSERVATION]
        super().__init__(sensed, features_dim=spaces.flatdim(sensed))
        self.flatten = th.nn.Flatten()

    @property
    def observation_space(self) -> spaces.Space:
        """The sensed observation's space: all the actor reads."""
        return self._observation_space

    def forward(self, observations: dict[str, th.Tensor]) -> th.Tensor:
        return self.flatten(observations[OBSERVATION])


class AsymmetricMlpExtractor(MlpExtractor):
    """SB3's ``MlpExtractor`` with inputs of their own: the policy network takes the actor's
    features (``actor_dim``), the value network the critic's (``critic_dim``)."""

    def __init__(
        self,
        actor_dim: int,
        critic_dim: int,
        net_arch: list[int] | dict[str, list[int]],
        activation_fn: type[th.nn.Module],
        device: th.device | str = "auto",
    ) -> None:
        super().__init__(actor_dim, net_arch, activation_fn, device)
        critic = MlpExtractor(critic_dim, net_arch, activation_fn, device)
        self.value_net = critic.value_net
        self.latent_dim_vf = critic.latent_dim_vf


class AsymmetricActorCriticPolicy(MultiInputActorCriticPolicy):
    """PPO's policy for ``{"observation", "privileged"}`` observations
    (:class:`PrivilegedVecEnv`): the critic's features extractor (SB3's
    ``CombinedExtractor``, or ``features_extractor_class``) reads both keys, the actor's
    (:class:`SensedExtractor`) the sensed observation alone, so ``share_features_extractor``
    is always False. The actor's first layer has as many inputs as the sensed observation
    has entries (:attr:`actor_observation_space`); the critic's the sum of both."""

    def __init__(
        self,
        observation_space: spaces.Dict,
        action_space: spaces.Space,
        lr_schedule: Any,
        *args: Any,
        share_features_extractor: bool = False,
        **kwargs: Any,
    ) -> None:
        if share_features_extractor:
            raise InvalidInputError(
                "AsymmetricActorCriticPolicy: share_features_extractor must be False (the "
                "actor's features leave the privileged channel out, the critic's do not)"
            )
        if not isinstance(observation_space, spaces.Dict) or set(observation_space.spaces) != {
            OBSERVATION,
            PRIVILEGED,
        }:
            raise InvalidInputError(
                "AsymmetricActorCriticPolicy needs a Dict observation space with the keys "
                f"{OBSERVATION!r} and {PRIVILEGED!r} (PrivilegedVecEnv), got {observation_space}"
            )
        super().__init__(
            observation_space,
            action_space,
            lr_schedule,
            *args,
            share_features_extractor=False,
            **kwargs,
        )

    @property
    def actor_observation_space(self) -> spaces.Space:
        """What the actor reads: the sensed observation's space."""
        return self.pi_features_extractor.observation_space

    def _build(self, lr_schedule: Any) -> None:
        # Before the networks and the optimizer are made: the actor's extractor reads the
        # sensed observation alone.
        self.features_extractor = SensedExtractor(self.observation_space)
        self.pi_features_extractor = self.features_extractor
        self.features_dim = self.features_extractor.features_dim
        super()._build(lr_schedule)

    def _build_mlp_extractor(self) -> None:
        self.mlp_extractor = AsymmetricMlpExtractor(
            self.pi_features_extractor.features_dim,
            self.vf_features_extractor.features_dim,
            net_arch=self.net_arch,
            activation_fn=self.activation_fn,
            device=self.device,
        )
