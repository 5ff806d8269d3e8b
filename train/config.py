"""Training configuration: defaults, YAML files and command-line flags, in that order."""

from __future__ import annotations

import argparse
import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml


@dataclass
class TrainConfig:
    """Everything one training run depends on."""

    algo: str = "ppo"
    """``ppo`` (default), ``sac`` or ``ppo_lstm`` (sb3-contrib's RecurrentPPO, by the RL Zoo's
    name for it: an LSTM policy, the memory of a recurrent network in irregular seas)."""
    propeller: bool = False
    """Without ``env_id``: train on ``WaveGlider-v0`` (True) or ``WaveGliderWings-v0`` (False)."""
    env_id: str = ""
    """The env id to train on (any of ``waveglider.env_ids()``); empty: the v0 id that
    ``propeller`` names (the committed v0 runs were trained that way)."""
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    """Arguments of the env (``gymnasium.make(env_id, **env_kwargs)``), over those of the id's
    hyperparameter entry (its ``env_kwargs``, as RL Zoo reads them)."""
    residual: float = 0.0
    """When > 0: residual learning on the id's tuned classical controller (``train.guidance``,
    gains of ``train/results/guidance.json``) — the env plays controller + ``residual`` ×
    policy output (clipped to [−1, 1]), so learning starts from the controller's behaviour."""
    residual_base_gains: dict[str, Any] | None = None
    """The gains of a residual run's base controller; None: the id's committed tuned gains
    (``train/results/guidance.json``). ``--long`` passes those a run's ``run.json`` recorded,
    so a later tuning does not change what it retrains."""
    residual_base_run: str = ""
    """When set (with ``residual`` > 0): the base is this saved run's policy (a distilled
    student, ``train.distill``) instead of a law, so reinforcement learning fine-tunes the
    student. The folder must be in ``out``, beside the run (``run.json`` names it), and the
    run's env arguments must be the base's."""
    frame_stack: int = 1
    """Observations stacked into each policy input (SB3 ``VecFrameStack``; 1: none), the
    memory a feed-forward policy gets in irregular seas."""
    privileged: bool = False
    """PPO with an asymmetric actor-critic (``waveglider.asymmetric``): the env is built with
    ``privileged_info=True`` (the irregular-sea ids) and the critic reads the privileged
    channel beside the sensed observation, the actor the sensed observation alone, so the
    saved policy plays on what a glider measures."""
    timesteps: int = 400_000
    """Environment steps of training."""
    num_envs: int = 16
    """Environments in the batch (PPO and ppo_lstm; SAC uses at most 4). From the command
    line, the id's entry's ``n_envs`` in ``train/hyperparams/<algo>.yml`` when neither a flag
    nor the ``--config`` file gives it."""
    seed: int = 0
    """Seed of the model and of the training environments."""
    env_threads: int = 2
    """Threads of the Rust batch."""
    torch_threads: int = 1
    """Torch intra-op threads (the small MLP gains nothing from more on 2 cores)."""
    eval_freq: int = 50_000
    """Evaluate every this many environment steps (0: never)."""
    checkpoint_freq: int = 100_000
    """Save a checkpoint every this many environment steps (0: never)."""
    curve_freq: int = 0
    """Every this many environment steps, score the policy as it stands on the id's tuning
    episodes into ``<run>/curve.json`` (the learning curve, ``train.curves``; 0: never)."""
    out: str = "train-out"
    """Folder for the model, checkpoints, TensorBoard logs and evaluations."""
    name: str = ""
    """Run name (default: ``<algo>_wings`` or ``<algo>_propeller``)."""
    progress: bool = True
    """Show a progress bar."""
    hyperparameters: dict[str, Any] = field(default_factory=dict)
    """Overrides of the algorithm's hyperparameters (SB3 keyword arguments)."""

    @property
    def resolved_env_id(self) -> str:
        """The id trained on."""
        return self.env_id or ("WaveGlider-v0" if self.propeller else "WaveGliderWings-v0")

    @property
    def run_name(self) -> str:
        if self.name:
            return self.name
        if not self.env_id:
            return f"{self.algo}_{'propeller' if self.propeller else 'wings'}"
        stack = f"_stack{self.frame_stack}" if self.frame_stack > 1 else ""
        residual = "_residual" if self.residual > 0 else ""
        if self.residual_base_run:
            residual += f"_on_{Path(self.residual_base_run).name}"
        privileged = "_privileged" if self.privileged else ""
        return f"{self.algo}_{run_suffix(self.env_id)}{residual}{privileged}{stack}"

    @property
    def run_dir(self) -> Path:
        return Path(self.out) / self.run_name


PPO_DEFAULTS: dict[str, Any] = {
    "n_steps": 256,
    "batch_size": 512,
    "n_epochs": 10,
    "learning_rate": 3e-4,
    "gamma": 0.99,
    "gae_lambda": 0.95,
    "clip_range": 0.2,
    "ent_coef": 0.0,
    "policy_kwargs": {"net_arch": [64, 64]},
}

PPO_LSTM_DEFAULTS: dict[str, Any] = {
    "n_steps": 128,
    "batch_size": 2048,
    "n_epochs": 5,
    "learning_rate": 3e-4,
    "gamma": 0.99,
    "gae_lambda": 0.95,
    "clip_range": 0.2,
    "ent_coef": 0.0,
    "policy_kwargs": {"net_arch": [64, 64], "lstm_hidden_size": 64, "enable_critic_lstm": True},
}
"""RecurrentPPO (``ppo_lstm``): 64-unit LSTMs for the actor and, of its own, the critic (in
a sea whose wave phase is not observed the value depends on the history as the action does),
before 64×64 layers; rollouts of 128 steps, cut into minibatches of 2048."""

SAC_DEFAULTS: dict[str, Any] = {
    "learning_rate": 3e-4,
    "buffer_size": 200_000,
    "batch_size": 256,
    "gamma": 0.99,
    "train_freq": 4,
    "gradient_steps": 1,
    "learning_starts": 5_000,
    "policy_kwargs": {"net_arch": [64, 64]},
}


ALGORITHM_DEFAULTS: dict[str, dict[str, Any]] = {
    "ppo": PPO_DEFAULTS,
    "sac": SAC_DEFAULTS,
    "ppo_lstm": PPO_LSTM_DEFAULTS,
}
"""The algorithms the training knows, with their default keyword arguments."""

ALGORITHMS = tuple(ALGORITHM_DEFAULTS)

DEFAULT_POLICIES = {"ppo": "MlpPolicy", "sac": "MlpPolicy", "ppo_lstm": "MlpLstmPolicy"}
"""The policy class of an algorithm's entry that names none."""


def run_suffix(env_id: str) -> str:
    """``WaveGliderWaypoint-v0`` → ``waypoint_v0``, ``WaveGlider-v1`` → ``propeller_v1``,
    ``WaveGliderWings-v1`` → ``wings_v1``: the run-name part of an id."""
    name, version = env_id.removeprefix("WaveGlider").split("-")
    return f"{(name or 'propeller').lower()}_{version}"


HYPERPARAMETERS = Path(__file__).parent / "hyperparams"
"""RL Zoo files, one per algorithm (``ppo.yml``, ``sac.yml``, ``ppo_lstm.yml``), that
``rl_zoo3.train -conf`` reads as they are: per env id, the policy, the normalisation, the
budget (``n_timesteps``, ``n_envs``) and the algorithm's keyword arguments."""

ZOO_RUN_KEYS = ("n_timesteps", "n_envs", "policy", "normalize", "env_kwargs")
"""Keys of an entry that describe the run (budget, policy class, normalisation, the env's
arguments), not the algorithm's keyword arguments."""

NORMALIZE_DEFAULT = {"norm_obs": True, "norm_reward": True}
"""The project's normalisation (VecNormalize of observations and rewards), used when an entry
names none: every committed model was trained with it."""


def zoo_entry(algo: str, env_id: str) -> dict[str, Any]:
    """The entry of ``env_id`` in ``train/hyperparams/<algo>.yml`` (empty if none)."""
    path = HYPERPARAMETERS / f"{algo}.yml"
    if not path.exists():
        return {}
    return dict((yaml.safe_load(path.read_text()) or {}).get(env_id, {}))


def entry(config: TrainConfig) -> dict:
    """The run's id's entry in ``train/hyperparams/<algo>.yml`` (ids given explicitly only;
    empty for the legacy v0 runs named by ``propeller``)."""
    return zoo_entry(config.algo, config.env_id) if config.env_id else {}


def env_kwargs(config: TrainConfig) -> dict:
    """The env's arguments: the id's entry's ``env_kwargs``, then the run's."""
    return {**entry(config).get("env_kwargs", {}), **config.env_kwargs}


def algorithm_kwargs(entry: dict[str, Any]) -> dict[str, Any]:
    """An entry's keyword arguments of the algorithm (without :data:`ZOO_RUN_KEYS`)."""
    return {k: v for k, v in entry.items() if k not in ZOO_RUN_KEYS}


def zoo_policy(entry: dict[str, Any], algo: str = "ppo") -> str:
    """An entry's policy class (the algorithm's :data:`DEFAULT_POLICIES` one when it names
    none: ``MlpPolicy``, or ``MlpLstmPolicy`` for ``ppo_lstm``)."""
    return str(entry.get("policy", DEFAULT_POLICIES.get(algo, "MlpPolicy")))


def zoo_normalize(entry: dict[str, Any]) -> dict[str, bool]:
    """An entry's VecNormalize switches, read as the RL Zoo reads ``normalize`` (true, a
    mapping, or the string of one); the project's runs always normalise, so an entry that
    turns both off is refused."""
    value = entry.get("normalize", True)
    if isinstance(value, str):
        import ast

        value = ast.literal_eval(value)
    switches = dict(NORMALIZE_DEFAULT)
    if isinstance(value, dict):
        switches.update({k: bool(v) for k, v in value.items() if k in switches})
    elif not value:
        switches = {k: False for k in switches}
    if not any(switches.values()):
        raise ValueError(
            "train/hyperparams: normalize is off; the project's training normalises "
            "observations and rewards (VecNormalize), as its committed models were trained"
        )
    return switches


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description="Train an SB3 agent on WaveGlider.")
    p.add_argument("--config", help="YAML file with TrainConfig fields")
    p.add_argument("--algo", choices=list(ALGORITHMS))
    p.add_argument("--propeller", action=argparse.BooleanOptionalAction, default=None)
    p.add_argument("--env", dest="env_id", help="env id (default: the v0 id of --propeller)")
    p.add_argument("--timesteps", type=int)
    p.add_argument("--frame-stack", type=int)
    p.add_argument("--residual", type=float, help="residual scale on the tuned controller")
    p.add_argument(
        "--privileged",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="PPO with an asymmetric actor-critic: the critic also reads the env's privileged "
        "channel (irregular-sea ids), the actor only the sensed observation",
    )
    p.add_argument(
        "--residual-base-run",
        help="with --residual: a saved run (a distilled student) in --out as the base",
    )
    p.add_argument("--num-envs", type=int)
    p.add_argument("--seed", type=int)
    p.add_argument("--env-threads", type=int)
    p.add_argument("--torch-threads", type=int)
    p.add_argument("--eval-freq", type=int)
    p.add_argument("--checkpoint-freq", type=int)
    p.add_argument("--curve-freq", type=int, help="score on the tuning seeds every N steps")
    p.add_argument("--out")
    p.add_argument("--name")
    p.add_argument("--no-progress", dest="progress", action="store_false", default=None)
    return p


def load(argv: list[str] | None = None) -> TrainConfig:
    """Defaults, then the YAML file, then the flags."""
    args = parser().parse_args(argv)
    values: dict[str, Any] = {}
    if args.config:
        with open(args.config) as f:
            values.update(yaml.safe_load(f) or {})
    known = {f.name for f in dataclasses.fields(TrainConfig)}
    unknown = set(values) - known
    if unknown:
        raise SystemExit(
            f"unknown keys in {args.config}: {sorted(unknown)}; known: {sorted(known)}"
        )
    for key, value in vars(args).items():
        if key != "config" and value is not None:
            values[key] = value
    if "num_envs" not in values and values.get("env_id"):
        budget = zoo_entry(values.get("algo", "ppo"), values["env_id"]).get("n_envs")
        if budget is not None:
            values["num_envs"] = int(budget)
    config = TrainConfig(**values)
    if config.timesteps <= 0 or config.num_envs <= 0 or config.frame_stack <= 0:
        raise SystemExit("--timesteps, --num-envs and --frame-stack must be positive")
    try:
        check(config)
    except ValueError as err:
        raise SystemExit(str(err)) from None
    return config


def check_residual_history(config: TrainConfig) -> None:
    """A residual run on a base law that reads the motion history (the fast ids' wave-aware
    law) needs an env with one."""
    from train.committed import base_gains
    from waveglider.controllers import guidance_gains

    try:
        gains = base_gains(config.env_id)
    except (KeyError, FileNotFoundError):
        return  # no committed gains: the run fails where it asks for them, by the id
    history = int(env_kwargs(config).get("motion_history", 0))
    if guidance_gains(gains).needs_history and history < 1:  # v0 gains: never
        raise ValueError(
            f"--residual: the base controller of {config.env_id} (train/results/"
            "guidance.json) reads the motion history; env_kwargs needs motion_history >= "
            f"1, got {history}"
        )


SCHEDULED = ("learning_rate", "clip_range", "clip_range_vf")
"""Keyword arguments that may be a linear schedule, written as the RL Zoo writes one."""


def linear_schedule(name: str, value: Any) -> Any:
    """``lin_<x>`` (the RL Zoo's notation) as the schedule SB3 calls with the progress left,
    falling linearly from ``x`` at the start to 0 at the end; any other value as it is. A
    malformed or non-positive ``x`` is refused, naming the argument."""
    if not isinstance(value, str) or not value.startswith("lin_"):
        return value
    try:
        start = float(value.removeprefix("lin_"))
    except ValueError:
        start = float("nan")
    if not start > 0 or start == float("inf"):
        raise ValueError(
            f"{name} must be a positive number or lin_<positive number>, got {value!r}"
        )
    return lambda progress_remaining: progress_remaining * start


def check_schedules(config: TrainConfig) -> None:
    """A ``lin_<x>`` schedule among the run's hyperparameters names a positive ``x``; other
    strings there are refused (YAML reads ``1e-3`` as one), naming the argument."""
    kwargs = {
        **ALGORITHM_DEFAULTS[config.algo],
        **algorithm_kwargs(entry(config)),
        **config.hyperparameters,
    }
    for key, value in kwargs.items():
        if key in SCHEDULED and isinstance(value, str):
            if not value.startswith("lin_"):
                raise ValueError(f"{key} must be a number or lin_<positive number>, got {value!r}")
            linear_schedule(key, value)


def check_residual_base_run(config: TrainConfig) -> None:
    """A saved run as the residual base: a residual run, in ``out`` (its ``run.json`` names
    the base by folder), of the run's id and env arguments."""
    from waveglider.errors import InvalidInputError
    from waveglider.policy import read_run

    base = Path(config.residual_base_run)
    if config.residual <= 0 or config.residual_base_gains:
        raise ValueError(
            "--residual-base-run needs --residual > 0 and no residual_base_gains, got residual "
            f"{config.residual} and gains {config.residual_base_gains}"
        )
    if not base.is_dir() or base.resolve().parent != Path(config.out).resolve():
        raise ValueError(
            f"--residual-base-run must be a run folder in --out ({config.out}), beside the "
            f"run, got {config.residual_base_run!r}"
        )
    if base.resolve() == config.run_dir.resolve():
        raise ValueError(
            f"--residual-base-run must be another run than the one trained, got "
            f"{config.residual_base_run!r} for both (--name {config.run_name!r})"
        )
    try:
        run = read_run(base)
    except InvalidInputError as e:
        raise ValueError(f"--residual-base-run {config.residual_base_run!r}: {e}") from e
    if run.frame_stack > 1 or run.algorithm == "ppo_lstm" or run.residual_base_run:
        raise ValueError(
            f"--residual-base-run {config.residual_base_run!r} must be a stateless policy on "
            "a law or on nothing (a student, a plain run), got frame stack "
            f"{run.frame_stack}, algorithm {run.algorithm!r}, base run {run.residual_base_run!r}"
        )
    if run.env_id != config.env_id or run.env_kwargs != env_kwargs(config):
        raise ValueError(
            f"--residual-base-run {config.residual_base_run!r} plays {run.env_id} with "
            f"{run.env_kwargs}; the run must too, got {config.env_id} with {env_kwargs(config)}"
        )


def check(config: TrainConfig) -> None:
    """Refuses a configuration that cannot train, with a ``ValueError`` naming the argument:
    an unknown ``--algo``, a learning curve without an id, or ``--privileged`` with another algorithm than PPO, without an
    env id, on an id without the privileged channel, or with ``privileged_info`` turned off
    in the env kwargs."""
    if config.algo not in ALGORITHMS:
        raise ValueError(f"--algo must be one of {', '.join(ALGORITHMS)}, got {config.algo!r}")
    if config.curve_freq < 0 or (config.curve_freq > 0 and not config.env_id):
        raise ValueError(
            "--curve-freq must be 0 or positive, and a learning curve needs --env (the tuning "
            f"episodes of an id), got {config.curve_freq} with env {config.env_id!r}"
        )
    check_schedules(config)
    if config.residual_base_run:
        check_residual_base_run(config)
    elif config.residual > 0 and config.env_id and not config.residual_base_gains:
        check_residual_history(config)
    if not config.privileged:
        return
    if config.algo != "ppo":
        raise ValueError(
            f"--privileged trains PPO's asymmetric actor-critic; --algo {config.algo} has "
            "none (use --algo ppo)"
        )
    if not config.env_id:
        raise ValueError("--privileged needs --env: an irregular-sea id with privileged info")
    import waveglider
    from waveglider.registration import ENV_IDS

    if config.env_id not in ENV_IDS:
        raise ValueError(f"--env {config.env_id!r} is not an id; the ids: {', '.join(ENV_IDS)}")
    with_channel = [i for i in ENV_IDS if "privileged_info" in waveglider.spec(i)["arguments"]]
    if config.env_id not in with_channel:
        raise ValueError(
            f"--privileged: {config.env_id!r} has no privileged channel (it takes no "
            f"privileged_info); the ids that have one: {', '.join(with_channel)}"
        )
    if config.env_kwargs.get("privileged_info", True) is not True:
        raise ValueError(
            "--privileged builds the env with privileged_info=True; env_kwargs sets "
            f"privileged_info={config.env_kwargs['privileged_info']!r}"
        )
