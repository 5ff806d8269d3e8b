"""The loader of a saved run, and the main metric of an episode.

A saved run is a directory with an SB3 ``model.zip``, its ``vecnormalize.pkl`` (if the run
normalised observations) and its ``run.json`` (env id and kwargs, algorithm — ``ppo``,
``sac`` or ``ppo_lstm`` — frame stack, residual and the gains of the residual's controller,
and whether the critic read the privileged channel). :func:`load_policy` is the one loader
of a saved run: the project's evaluation harness, the RLlib evaluation and ``waveglider
replay`` all play a run through it, so a replay plays the policy the evaluation scored.
A PPO or SAC run's actor is evaluated by the core in a fixed order from the run's
``network.npz`` (:class:`Network`: the same actions on every machine, and no torch or
stable-baselines3 needed); a ``ppo_lstm`` run needs stable-baselines3 and sb3-contrib, and
is evaluated by torch. A residual run's controller is
:func:`waveglider.controllers.classical_policy` with the gains recorded in ``run.json``.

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
    residual_base_run: str | None = None
    """A residual run learned on a saved policy (a distilled student) instead of a law: that
    run's folder name, a sibling of this run's folder (an absolute path for a copy saved
    elsewhere, such as a learning curve's scratch copy in training)."""
    residual_base_sha256: str | None = None
    """The digest of that base's network (:func:`run_digest`) when it was trained on."""
    privileged: bool = False
    """An asymmetric actor-critic (its critic read the privileged channel in training)."""


STUDENT_FILE = "student.json"
"""A distilled student's record (``train.distill``), beside its ``network.npz``."""


def read_run(directory: str | Path) -> RunInfo:
    """The run of ``directory``: an SB3 run (``model.zip`` required, ``run.json`` read when
    present), or a distilled student (``network.npz`` and ``student.json``, algorithm
    ``"dagger"``, played by the fixed-order network, on top of the controller its
    ``student.json`` names when it learned a residual)."""
    directory = Path(directory)
    if not (directory / "model.zip").exists():
        student = directory / STUDENT_FILE
        if student.exists() and (directory / NETWORK_FILE).exists():
            record = json.loads(student.read_text())
            if record.get("privileged"):
                raise InvalidInputError(
                    f"policy {str(directory)!r}: a privileged student reads the privileged "
                    "channel besides the observation; train.distill plays it"
                )
            return RunInfo(
                directory=directory,
                env_id=record["env_id"],
                env_kwargs=dict(record.get("env_kwargs") or {}),
                algorithm="dagger",
                residual=float(record.get("residual", 0.0)),
                residual_base_gains=record.get("residual_base_gains"),
            )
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
        residual_base_run=run.get("residual_base_run"),
        residual_base_sha256=run.get("residual_base_sha256"),
        privileged=bool(run.get("privileged", False)),
    )


def residual_actions(base: Policy, scale: float, obs: np.ndarray, actions: Any) -> np.ndarray:
    """The residual policy's action: the controller's plus ``scale`` × the learned one."""
    return np.clip(base(obs) + scale * np.asarray(actions), -1.0, 1.0).astype(np.float32)


def run_digest(directory: str | Path) -> str:
    """SHA-256 of a saved run's network: its ``network.npz`` where it has one, else its
    ``model.zip`` (what a residual run on it records, so a changed base is caught)."""
    import hashlib

    directory = Path(directory)
    path = directory / NETWORK_FILE
    if not path.exists():
        path = directory / "model.zip"
    return hashlib.sha256(path.read_bytes()).hexdigest()


def base_run_policy(run: RunInfo) -> Policy:
    """The saved policy a residual run learned a correction of (``residual_base_run``, a
    sibling folder), checked to be of the same id and env arguments and, where the run
    recorded it, the same network it was trained on."""
    name = str(run.residual_base_run)
    # A bare name: a sibling folder (a finished run); an absolute path: a run in training.
    base_dir = Path(name) if Path(name).is_absolute() else run.directory.parent / name
    if not (Path(name).is_absolute() or Path(name).name == name) or not base_dir.is_dir():
        raise InvalidInputError(
            f"policy {str(run.directory)!r}: residual_base_run must name a run folder beside "
            f"it, got {name!r} (no folder {str(base_dir)!r})"
        )
    base = read_run(base_dir)
    if base.env_id != run.env_id or base.env_kwargs != run.env_kwargs:
        raise InvalidInputError(
            f"policy {str(run.directory)!r}: its base {name!r} plays {base.env_id} with "
            f"{base.env_kwargs}, expected {run.env_id} with {run.env_kwargs}"
        )
    digest = run_digest(base_dir)
    if run.residual_base_sha256 and digest != run.residual_base_sha256:
        raise InvalidInputError(
            f"policy {str(run.directory)!r}: its base {name!r} is not the one it was trained "
            f"on (network sha256 {digest}, expected {run.residual_base_sha256})"
        )
    return load_policy(base_dir)


def base_controller(run: RunInfo) -> Policy:
    """The classical controller a residual run learned a correction of: its id's controller
    (:func:`waveglider.controllers.classical_policy`) with the gains its ``run.json``
    recorded; or the saved policy it names (:func:`base_run_policy`)."""
    from waveglider.controllers import classical_policy

    if run.residual_base_run:
        return base_run_policy(run)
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


NETWORKS = ("auto", "fixed", "torch")
"""How :func:`load_policy` evaluates a run's network: ``"fixed"`` in the core's fixed order
(:class:`Network`, the same bits on every machine), ``"torch"`` by torch (its CPU kernels,
whose last bits depend on the CPU), ``"auto"`` fixed wherever the network allows it (every
PPO, SAC and privileged PPO run) and torch for the rest (``ppo_lstm``)."""

NETWORK_FILE = "network.npz"
"""A run's exported actor (:meth:`Network.save`), beside its ``model.zip``."""


@dataclass(frozen=True)
class Network:
    """A saved run's deterministic actor as plain arrays, evaluated by the core in a fixed
    order (``waveglider._core.Mlp``: float64 products and sums in index order, the core's own
    tanh), so its actions have the same bits on every machine and need neither torch nor
    stable-baselines3.

    The layers are SB3's (``mlp_extractor.policy_net`` and ``action_net`` of PPO, or
    ``latent_pi`` and ``mu`` of SAC, whose output is squashed by tanh), in float32 as trained;
    the observation normalisation is the run's ``vecnormalize.pkl`` statistics (of the sensed
    key, for a privileged run). The actions then follow SB3's ``predict``: clipped to the
    action space (PPO) or mapped from [−1, 1] onto it (SAC)."""

    layers: tuple[tuple[np.ndarray, np.ndarray], ...]
    """(weights (outputs, inputs), bias (outputs,)) of each layer, float32, the head last."""
    activation: str
    """``"tanh"`` or ``"relu"``, after every layer but the head."""
    squash: bool
    """tanh on the head (SAC)."""
    low: np.ndarray
    """The action space's lower bounds (float32)."""
    high: np.ndarray
    """… and upper bounds."""
    obs_mean: np.ndarray | None = None
    """The run's observation normalisation (None: the run did not normalise)."""
    obs_var: np.ndarray | None = None
    clip_obs: float = 10.0
    epsilon: float = 1e-8

    def save(self, path: str | Path) -> None:
        """Writes the network as one ``.npz`` (plain arrays, no pickle)."""
        arrays: dict[str, np.ndarray] = {
            "activation": np.array(self.activation),
            "squash": np.array(self.squash),
            "low": self.low,
            "high": self.high,
            "clip_obs": np.array(self.clip_obs),
            "epsilon": np.array(self.epsilon),
        }
        if self.obs_mean is not None and self.obs_var is not None:
            arrays["obs_mean"], arrays["obs_var"] = self.obs_mean, self.obs_var
        for k, (w, b) in enumerate(self.layers):
            arrays[f"weight{k}"], arrays[f"bias{k}"] = w, b
        with Path(path).open("wb") as f:
            np.savez(f, **arrays)

    @classmethod
    def load(cls, path: str | Path) -> Network:
        """The network of a :meth:`save` file."""
        with np.load(path, allow_pickle=False) as z:
            count = sum(1 for k in z.files if k.startswith("weight"))
            return cls(
                layers=tuple((z[f"weight{k}"], z[f"bias{k}"]) for k in range(count)),
                activation=str(z["activation"]),
                squash=bool(z["squash"]),
                low=z["low"],
                high=z["high"],
                obs_mean=z["obs_mean"] if "obs_mean" in z.files else None,
                obs_var=z["obs_var"] if "obs_var" in z.files else None,
                clip_obs=float(z["clip_obs"]),
                epsilon=float(z["epsilon"]),
            )

    def equals(self, other: Network) -> bool:
        """Whether both hold the same bits."""

        def same(a: Any, b: Any) -> bool:
            if a is None or b is None:
                return a is None and b is None
            a, b = np.asarray(a), np.asarray(b)
            return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()

        return (
            len(self.layers) == len(other.layers)
            and all(
                same(w, v) and same(b, c)
                for (w, b), (v, c) in zip(self.layers, other.layers, strict=True)
            )
            and (self.activation, self.squash, self.clip_obs, self.epsilon)
            == (other.activation, other.squash, other.clip_obs, other.epsilon)
            and all(
                same(getattr(self, k), getattr(other, k))
                for k in ("low", "high", "obs_mean", "obs_var")
            )
        )

    def policy(self) -> Policy:
        """The batch policy: observations (n, inputs) → actions (n, outputs) float32."""
        from waveglider import _core

        mlp = _core.Mlp(list(self.layers), self.activation, self.squash)
        low, high = self.low, self.high
        scale = None
        if self.obs_mean is not None and self.obs_var is not None:
            scale = np.sqrt(self.obs_var + self.epsilon)

        def act(obs: np.ndarray) -> np.ndarray:
            x = np.asarray(obs, dtype=np.float32)
            if scale is not None:
                x = np.clip((x - self.obs_mean) / scale, -self.clip_obs, self.clip_obs)
                x = x.astype(np.float32)
            out = mlp(np.asarray(x, dtype=np.float64)).astype(np.float32)
            if self.squash:
                return low + (0.5 * (out + 1.0) * (high - low))
            return np.clip(out, low, high)

        return act


def export_network(run: RunInfo, model: Any = None, normalizer: Any = None) -> Network | None:
    """The :class:`Network` of a saved run's actor, or None where it is not a plain MLP of a
    flat observation (a ``ppo_lstm`` run, a state-dependent exploration, a feature extractor
    of its own). Reads ``model.zip`` (and ``vecnormalize.pkl``) with stable-baselines3 unless
    ``model`` (and ``normalizer``) are given."""
    if run.algorithm == "ppo_lstm":
        return None
    from torch import nn

    if model is None:
        model = load_model(run)
        normalizer = load_normalizer(run)
    policy = model.policy
    if run.algorithm == "sac":
        actor = policy.actor
        if actor.use_sde:
            return None
        modules, squash, extractor = [*actor.latent_pi, actor.mu], True, actor.features_extractor
    else:
        if getattr(policy, "squash_output", False):
            return None
        modules = [*policy.mlp_extractor.policy_net, policy.action_net]
        squash, extractor = False, policy.pi_features_extractor
    if type(extractor).__name__ not in ("FlattenExtractor", "SensedExtractor"):
        return None
    if extractor.features_dim != modules[0].in_features:
        return None
    layers, activations = [], set()
    for m in modules:
        if isinstance(m, nn.Linear):
            w = m.weight.detach().cpu().numpy().astype(np.float32)
            b = m.bias.detach().cpu().numpy().astype(np.float32)
            layers.append((w, b))
        elif isinstance(m, nn.Tanh):
            activations.add("tanh")
        elif isinstance(m, nn.ReLU):
            activations.add("relu")
        else:
            return None
    if len(activations) > 1:
        return None
    space = model.action_space
    mean = var = None
    clip, eps = 10.0, 1e-8
    if normalizer is not None and normalizer.norm_obs:
        rms = normalizer.obs_rms
        if isinstance(rms, dict):
            from waveglider.asymmetric import OBSERVATION

            rms = rms[OBSERVATION] if OBSERVATION in normalizer.norm_obs_keys else None
        if rms is not None:
            mean, var = np.asarray(rms.mean), np.asarray(rms.var)
        clip, eps = float(normalizer.clip_obs), float(normalizer.epsilon)
    return Network(
        layers=tuple(layers),
        activation=activations.pop() if activations else "tanh",
        squash=squash,
        low=np.asarray(space.low, np.float32),
        high=np.asarray(space.high, np.float32),
        obs_mean=mean,
        obs_var=var,
        clip_obs=clip,
        epsilon=eps,
    )


def load_normalizer(run: RunInfo) -> Any:
    """The run's VecNormalize (``vecnormalize.pkl``), or None."""
    norm = run.directory / "vecnormalize.pkl"
    if not norm.exists():
        return None
    import pickle

    with norm.open("rb") as f:
        return pickle.load(f)


def write_network(directory: str | Path) -> Network | None:
    """Exports a saved run's actor into its ``network.npz`` (:data:`NETWORK_FILE`) and returns
    it; None (and no file) where the network is not a plain MLP (:func:`export_network`)."""
    run = read_run(directory)
    network = export_network(run)
    if network is not None:
        network.save(run.directory / NETWORK_FILE)
    return network


def run_network(run: RunInfo) -> Network | None:
    """The run's :class:`Network`: its ``network.npz`` where it has one (read without torch),
    else exported from ``model.zip`` (None where the network is not a plain MLP)."""
    path = run.directory / NETWORK_FILE
    if path.exists():
        return Network.load(path)
    return export_network(run)


def load_policy(directory: str | Path, network: str = "auto") -> Policy:
    """The deterministic batch policy of a saved run, as its ``run.json`` describes it: the
    run's network behind its observation normalisation; with a frame stack of its own when
    the run stacked frames (VecFrameStack's layout, oldest first, zeros before the first
    observation); for residual runs, on top of the controller with the gains recorded in
    ``run.json`` (:func:`base_controller`).

    ``network`` (:data:`NETWORKS`) says how the network is evaluated. ``"auto"`` (the
    harness's, the summary's and the replay's) evaluates every PPO, SAC and privileged PPO
    run in the core's fixed order (:class:`Network`, from the run's ``network.npz``, which
    needs neither torch nor stable-baselines3, or exported from ``model.zip`` when it has
    none): its actions are the same on every machine. A ``ppo_lstm`` run is evaluated by
    torch, whose last bits depend on the CPU (docs/reliability.md gives the tolerance its
    numbers are reproduced within). ``"torch"`` evaluates any run with the SB3 model;
    ``"fixed"`` refuses a run whose network it cannot take.

    A ``ppo_lstm`` run keeps the LSTM state of each env from call to call, starting from
    zeros with ``episode_start`` true on the first call. A stacked or recurrent policy thus
    expects to be called from each env's reset on, once per step, on the same batch of envs
    (the harness's ``run``: one episode per env), and a new set of episodes takes a new policy
    (calling it on a batch of another size is an error).

    A privileged run (an asymmetric actor-critic, :mod:`waveglider.asymmetric`) plays on the
    sensed observation alone, as every other run: its actor never reads the privileged key
    (the torch model is fed zeros there)."""
    if network not in NETWORKS:
        raise InvalidInputError(
            f"network must be one of {', '.join(map(repr, NETWORKS))}, got {network!r}"
        )
    run = read_run(directory)
    if run.algorithm == "dagger" and network == "torch":
        raise InvalidInputError(
            f"network 'torch': {str(run.directory)!r} is a distilled student with no torch "
            "model; use network='auto' or 'fixed'"
        )
    fixed = run_network(run) if network != "torch" else None
    if network == "fixed" and fixed is None:
        raise InvalidInputError(
            f"network 'fixed': the network of {str(run.directory)!r} ({run.algorithm}) is not "
            "a plain MLP of a flat observation; use network='torch'"
        )
    act = fixed.policy() if fixed is not None else torch_actions(run)
    stack = run.frame_stack
    residual = run.residual
    base = base_controller(run) if residual > 0 else None
    recurrent = fixed is None and run.algorithm == "ppo_lstm"
    frames: list[np.ndarray] = []
    batch: list[int] = []  # the number of envs, fixed by the first call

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
        actions = act(obs)
        if base is not None:
            return residual_actions(base, residual, raw, actions)
        return actions

    return policy


def torch_actions(run: RunInfo) -> Policy:
    """The SB3 model's deterministic actions for (stacked) observations, behind the run's
    normalisation; an LSTM run keeps its state from call to call."""
    model = load_model(run)
    normalizer = load_normalizer(run)
    recurrent = run.algorithm == "ppo_lstm"
    privileged_shape = None
    if run.privileged:
        from waveglider.asymmetric import PRIVILEGED

        privileged_shape = model.observation_space[PRIVILEGED].shape
    lstm_state: list[Any] = [None]

    def act(obs: np.ndarray) -> np.ndarray:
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
            return actions
        actions, _ = model.predict(model_obs, deterministic=True)
        return actions

    return act
