"""Trains one agent (PPO by default, SAC, or RecurrentPPO as ``ppo_lstm``) on the native
SB3 VecEnv; ``--privileged`` trains PPO with an asymmetric actor-critic whose critic reads
the env's privileged channel (``waveglider.asymmetric``).

    python -m train.train [--algo ppo|sac|ppo_lstm] [--env ID] [--privileged] [--residual R]
                          [--propeller] [--timesteps N] [--config run.yaml]

Writes ``<out>/<run>/``: ``model.zip``, ``vecnormalize.pkl`` (observation and reward
normalisation), ``network.npz`` (the actor for the fixed-order evaluation,
``waveglider.policy.Network``; not for ``ppo_lstm``), ``run.json``, ``config.yaml``, ``checkpoints/``, ``tensorboard/`` and the evaluation
callback's ``evaluations.npz``.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import os
from pathlib import Path

import yaml

from train.committed import base_gains
from train.config import (
    ALGORITHM_DEFAULTS,
    SCHEDULED,
    TrainConfig,
    algorithm_kwargs,
    check,
    entry,
    env_kwargs,
    linear_schedule,
    load,
    zoo_normalize,
    zoo_policy,
)
from waveglider.controllers import classical_policy
from waveglider.policy import load_policy, residual_actions, run_digest, write_network


def configure_threads(torch_threads: int) -> None:
    """One torch thread by default: on 2 cores the env batch takes the other."""
    os.environ.setdefault("OMP_NUM_THREADS", str(torch_threads))
    import torch

    torch.set_num_threads(torch_threads)


def make_venv(config: TrainConfig, seed: int, num_envs: int):
    from stable_baselines3.common.vec_env import VecFrameStack, VecMonitor, VecNormalize

    from waveglider.sb3 import WaveGliderVecEnv

    if config.env_id:
        venv = WaveGliderVecEnv(
            num_envs,
            env_id=config.env_id,
            num_threads=config.env_threads,
            seed=seed,
            # A privileged run's training env reports the channel its critic reads; the
            # policy plays (and run.json records) the env without it.
            **{**env_kwargs(config), **({"privileged_info": True} if config.privileged else {})},
        )
    else:
        venv = WaveGliderVecEnv(
            num_envs, num_threads=config.env_threads, seed=seed, propeller=config.propeller
        )
    if config.residual_base_run:
        base = load_policy(config.residual_base_run)
        venv = ResidualVecEnv(venv, base, config.residual)
    elif config.residual > 0:
        base = base_controller(config.env_id, residual_gains(config))
        venv = ResidualVecEnv(venv, base, config.residual)
    if config.privileged:
        # Above the residual wrapper, which plays the controller on the array observation.
        from waveglider.asymmetric import PrivilegedVecEnv

        venv = PrivilegedVecEnv(venv)
    gamma = hyperparameters(config).get("gamma", 0.99)
    venv = VecMonitor(venv)
    if config.frame_stack > 1:
        venv = VecFrameStack(venv, config.frame_stack)
    # A Dict observation (--privileged) is normalised key by key, both keys.
    return VecNormalize(venv, gamma=gamma, **zoo_normalize(entry(config)))


def residual_gains(config: TrainConfig) -> dict:
    """The gains of a residual run's base: the run's own, or the id's committed ones."""
    return config.residual_base_gains or base_gains(config.env_id)


def base_controller(env_id: str, gains: dict):
    """``env_id``'s classical controller with ``gains``, as a batch policy
    (``waveglider.controllers.classical_policy``, which the loader of saved runs plays too)."""
    return classical_policy(env_id, gains)


def _residual_wrapper():
    from stable_baselines3.common.vec_env import VecEnvWrapper

    class ResidualVecEnv(VecEnvWrapper):
        """Plays ``base(obs) + scale × action``: the agent learns a correction of ``base``."""

        def __init__(self, venv, base, scale: float) -> None:
            super().__init__(venv)
            self.base, self.scale, self._obs = base, scale, None

        def reset(self):
            self._obs = self.venv.reset()
            return self._obs

        def step_async(self, actions) -> None:
            self.venv.step_async(residual_actions(self.base, self.scale, self._obs, actions))

        def step_wait(self):
            obs, rewards, dones, infos = self.venv.step_wait()
            self._obs = obs  # after an autoreset: the new episode's first observation
            return obs, rewards, dones, infos

    return ResidualVecEnv


def ResidualVecEnv(venv, base, scale: float):
    """The residual-learning wrapper (SB3 imported only when used)."""
    return _residual_wrapper()(venv, base, scale)


def hyperparameters(config: TrainConfig) -> dict:
    """The algorithm's keyword arguments: the defaults, then the id's entry in
    ``train/hyperparams/<algo>.yml`` (without its run keys: budget, policy, normalisation),
    then the run's overrides."""
    defaults = ALGORITHM_DEFAULTS[config.algo]
    return {**defaults, **algorithm_kwargs(entry(config)), **config.hyperparameters}


def model_kwargs(config: TrainConfig) -> dict:
    """:func:`hyperparameters` as the algorithm takes them: ``lin_<x>`` schedules of
    :data:`SCHEDULED` made callables (``run.json`` keeps the string)."""
    kwargs = hyperparameters(config)
    return {k: linear_schedule(k, v) if k in SCHEDULED else v for k, v in kwargs.items()}


def algorithm_class(algo: str):
    """The SB3 class of ``algo``: PPO, SAC, or sb3-contrib's RecurrentPPO (``ppo_lstm``)."""
    if algo == "ppo_lstm":
        from sb3_contrib import RecurrentPPO

        return RecurrentPPO
    from stable_baselines3 import PPO, SAC

    return {"ppo": PPO, "sac": SAC}[algo]


def policy_class(config: TrainConfig):
    """The policy: the entry's (``MlpPolicy``, ``MlpLstmPolicy`` for ppo_lstm), or with
    ``privileged`` the asymmetric actor-critic for the Dict observation of
    ``waveglider.asymmetric.PrivilegedVecEnv``."""
    if config.privileged:
        from waveglider.asymmetric import AsymmetricActorCriticPolicy

        return AsymmetricActorCriticPolicy
    return zoo_policy(entry(config), config.algo)


def build_model(config: TrainConfig, venv):
    # TensorBoard logs when the package is installed (the `train` extra has it).
    has_tensorboard = importlib.util.find_spec("tensorboard") is not None
    tensorboard = str(config.run_dir / "tensorboard") if has_tensorboard else None
    algo = algorithm_class(config.algo)
    return algo(
        policy_class(config),
        venv,
        seed=config.seed,
        device="cpu",
        tensorboard_log=tensorboard,
        verbose=0,
        **model_kwargs(config),
    )


def callbacks(config: TrainConfig, venv):
    from stable_baselines3.common.callbacks import CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecNormalize

    result = []
    per_call = venv.num_envs
    if config.curve_freq > 0:
        from train.curves import tuning_curve_callback

        def save(directory: Path) -> None:
            curve.model.save(directory / "model.zip")  # the model this callback trains
            venv.save(str(directory / "vecnormalize.pkl"))
            write_run_json(config, venv.num_envs, "in training", directory)

        curve = tuning_curve_callback(
            save, config.env_id, env_kwargs(config), config.curve_freq, config.run_dir
        )
        result.append(curve)
    if config.checkpoint_freq > 0:
        result.append(
            CheckpointCallback(
                save_freq=max(1, config.checkpoint_freq // per_call),
                save_path=str(config.run_dir / "checkpoints"),
                name_prefix="model",
                save_vecnormalize=True,
            )
        )
    if config.eval_freq > 0:
        eval_env = make_venv(config, seed=config.seed + 10_000, num_envs=4)
        assert isinstance(eval_env, VecNormalize)
        eval_env.training = False
        eval_env.norm_reward = False
        result.append(
            EvalCallback(
                eval_env,
                n_eval_episodes=4,
                eval_freq=max(1, config.eval_freq // per_call),
                log_path=str(config.run_dir),
                best_model_save_path=None,
                deterministic=True,
                verbose=0,
            )
        )
    return result


def sync_eval_normalization(callbacks_list, venv) -> None:
    """The evaluation env uses the training env's running observation statistics."""
    from stable_baselines3.common.callbacks import EvalCallback

    for cb in callbacks_list:
        if isinstance(cb, EvalCallback):
            cb.eval_env.obs_rms = venv.obs_rms


def train(config: TrainConfig) -> Path:
    """Trains, saves and returns the run folder."""
    check(config)
    configure_threads(config.torch_threads)
    source = commit()  # the code as training starts
    num_envs = config.num_envs if config.algo != "sac" else min(config.num_envs, 4)
    venv = make_venv(config, seed=config.seed, num_envs=num_envs)
    model = build_model(config, venv)
    cbs = callbacks(config, venv)
    sync_eval_normalization(cbs, venv)
    config.run_dir.mkdir(parents=True, exist_ok=True)
    with open(config.run_dir / "config.yaml", "w") as f:
        yaml.safe_dump(dataclasses.asdict(config), f, sort_keys=True)
    model.learn(
        total_timesteps=config.timesteps,
        callback=cbs,
        progress_bar=config.progress,
        tb_log_name=config.run_name,
    )
    model.save(config.run_dir / "model.zip")
    venv.save(str(config.run_dir / "vecnormalize.pkl"))
    write_run_json(config, num_envs, source)
    write_network(config.run_dir)
    return config.run_dir


def commit() -> str:
    """The checkout's commit (with ``-dirty`` when files differ), or ``unknown``."""
    import subprocess

    root = Path(__file__).parents[1]
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + ("-dirty" if dirty else "")


def write_run_json(
    config: TrainConfig, num_envs: int, source: str, directory: Path | None = None
) -> None:
    """``run.json`` (in ``directory``, default the run's folder): what the model is and how to
    make it again."""
    import json

    import waveglider

    run = {
        "env_id": config.resolved_env_id,
        "env_kwargs": env_kwargs(config) if config.env_id else {"propeller": config.propeller},
        "algorithm": config.algo,
        "timesteps": config.timesteps,
        "num_envs": num_envs,
        "frame_stack": config.frame_stack,
        "residual": config.residual,
        "residual_base_gains": (
            residual_gains(config) if config.residual > 0 and not config.residual_base_run else None
        ),
        # The base run by folder name beside the run; a scratch copy in training (the
        # learning curve's) by its absolute path.
        **(
            {
                "residual_base_run": base_run_record(config, directory),
                "residual_base_sha256": run_digest(config.residual_base_run),
            }
            if config.residual_base_run
            else {}
        ),
        "privileged": config.privileged,
        "curve_freq": config.curve_freq,
        "checkpoint_freq": config.checkpoint_freq,
        "seed": config.seed,
        "hyperparameters": hyperparameters(config),
        "commit": source,
        "waveglider": waveglider.__version__,
    }
    path = (directory or config.run_dir) / "run.json"
    path.write_text(json.dumps(run, indent=1, default=str) + "\n")


def base_run_record(config: TrainConfig, directory: Path | None) -> str:
    """How ``run.json`` names the base run: its folder's name where the run is saved beside
    it, its absolute path elsewhere."""
    base = Path(config.residual_base_run).resolve()
    here = (directory or config.run_dir).resolve()
    return base.name if here.parent == base.parent else str(base)


def main(argv: list[str] | None = None) -> None:
    run_dir = train(load(argv))
    print(f"saved {run_dir / 'model.zip'} and {run_dir / 'vecnormalize.pkl'}")


if __name__ == "__main__":
    main()
