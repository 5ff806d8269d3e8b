"""PPO on RLlib's current API stack, every EnvRunner stepping the native Rust vector env.

    python -m train.rllib --env WaveGliderWings-v0 --num-env-runners 2 --timesteps 200000
        [--num-envs-per-runner 8] [--env-kwargs JSON] [--seed 0] [--out DIR]
        [--address ADDR] [--restore CKPT] [--measure-throughput]

Writes ``DIR`` (default ``rllib-out``): ``checkpoints/iter_NNNNNN/`` (RLlib checkpoints,
``Algorithm.restore_from_path`` format), ``run.json`` (env id and kwargs, algorithm,
hyperparameters, timesteps, seed, segments of the run, checkpoints) and the evaluation of
the final policy on the id's held-out set through :func:`train.harness.run_held_out`, the
harness of every policy of the project (``run.json["evaluation"]``). ``--restore CKPT`` continues a run from a checkpoint up to
``--timesteps`` in total.

How the env reaches the EnvRunners
----------------------------------
The env is registered with ``ray.tune.registry.register_env`` (Gymnasium's registry is per
process, so it does not reach Ray workers) under ``waveglider_rllib`` with
:func:`make_env` as creator, and the config asks for Gymnasium's ``VECTOR_ENTRY_POINT``
vectorize mode. The installed RLlib's single-env EnvRunner (its ``make_env``) then registers a
temporary Gymnasium id whose ``vector_entry_point`` is our creator and calls
``gym.make_vec(..., num_envs=num_envs_per_env_runner,
vectorization_mode=VECTOR_ENTRY_POINT)``; the creator itself calls ``gym.make_vec`` on the
requested id in the same mode, so each EnvRunner steps one
:class:`waveglider.vector.WaveGliderVectorEnv` (the id's registered ``vector_entry_point``):
one Rust batch of ``num_envs_per_env_runner`` gliders, autoreset ``NEXT_STEP`` (what RLlib
expects), wrapped only by RLlib's ``DictInfoToList``.

One gap remains, and it concerns seeding. On that route RLlib hands the creator
``env_ctx | {"num_envs": n}``: ``EnvContext`` is a ``dict`` subclass and ``dict.__or__``
returns a plain ``dict``, so the creator does not see ``worker_index`` or ``num_workers``
(``vector_index`` has no meaning either: one creator call builds the whole batch). RLlib
also seeds the batch itself, once, with ``config.seed + worker_index``, and the Rust batch
gives env i the seed ``s + i``, so runner 1 and runner 2 would share all but one stream.
The closest working route, used here: the creator wraps the batch in :class:`SeedStreams`,
and an ``on_environment_created`` callback (which does get the ``EnvContext``) tells it
its runner's worker index. :class:`SeedStreams` replaces the seed of RLlib's initial reset
by :func:`stream_seed`, so env ``vector_index`` of runner ``worker_index`` starts from

    ((seed * 256 + segment) * 2**16 + worker_index) * 2**16 + vector_index

(``segment`` counts the restores of a run): a run is reproducible, and no two envs of a run,
or of two runs with different seeds, share a stream. Later resets continue each env's
stream in Rust.

The Rust batch runs ``--env-threads`` threads (default 1), and each EnvRunner reserves as
many CPUs (``num_cpus_per_env_runner``). RLlib reseeds torch and numpy on each runner with
``config.seed + worker_index``; the RLlib seed is derived from ``--seed`` and the segment.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

ENV_NAME = "waveglider_rllib"
"""The name :func:`make_env` is registered under with ``ray.tune.registry.register_env``."""

ALGORITHM = "PPO"

PPO_DEFAULTS: dict[str, Any] = {
    "lr": 3e-4,
    "gamma": 0.99,
    "lambda_": 0.95,
    "clip_param": 0.2,
    "entropy_coeff": 0.0,
    "vf_loss_coeff": 0.5,
    "train_batch_size_per_learner": 4096,
    "minibatch_size": 512,
    "num_epochs": 10,
}
"""PPO hyperparameters (``PPOConfig.training`` keywords); ``--hyperparameters`` overrides."""

MAX_SEED = 2**24
MAX_SEGMENT = 2**8
MAX_INDEX = 2**16


def stream_seed(seed: int, worker_index: int, segment: int = 0) -> int:
    """The seed of env 0 of runner ``worker_index``'s batch; env i of the batch gets this + i.

    ``seed`` in [0, 2**24), ``segment`` (restores so far) in [0, 256), ``worker_index`` and
    the batch size below 2**16: the layout keeps every (seed, segment, worker, env) apart.
    """
    if not 0 <= seed < MAX_SEED:
        raise ValueError(f"seed must be in [0, {MAX_SEED}), got {seed}")
    if not 0 <= segment < MAX_SEGMENT:
        raise ValueError(f"segment must be in [0, {MAX_SEGMENT}), got {segment}")
    if not 0 <= worker_index < MAX_INDEX:
        raise ValueError(f"worker_index must be in [0, {MAX_INDEX}), got {worker_index}")
    return ((seed * MAX_SEGMENT + segment) * MAX_INDEX + worker_index) * MAX_INDEX


def rllib_seed(seed: int, segment: int = 0) -> int:
    """RLlib's ``config.seed`` (torch, numpy and ``random`` on the learner and the runners)."""
    state = np.random.SeedSequence([seed, segment]).generate_state(1, np.uint32)[0]
    return int(state) % 2**30


class SeedStreams(gym.vector.VectorWrapper):
    """Gives each env of an EnvRunner's batch its own stream (see the module docstring).

    ``worker_index`` is set by :func:`on_environment_created`; a seeded reset before that is
    an error rather than a silent overlap of streams.
    """

    def __init__(self, env: gym.vector.VectorEnv, seed: int, segment: int = 0) -> None:
        super().__init__(env)
        if env.num_envs > MAX_INDEX:
            raise ValueError(f"at most {MAX_INDEX} envs per runner, got {env.num_envs}")
        self.seed = seed
        self.segment = segment
        self.worker_index: int | None = None
        stream_seed(seed, 0, segment)  # validates the range now

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Any, dict[str, Any]]:
        if seed is not None:
            if self.worker_index is None:
                raise RuntimeError(
                    "SeedStreams: the runner's worker index is unknown; build the algorithm "
                    "config with train.rllib.build_config (it installs the callback)"
                )
            seed = self.base_seed
        return self.env.reset(seed=seed, options=options)

    @property
    def base_seed(self) -> int:
        assert self.worker_index is not None
        return stream_seed(self.seed, self.worker_index, self.segment)


def make_env(config: dict[str, Any]) -> gym.vector.VectorEnv:
    """The creator registered with RLlib: the id's Rust vector env, in ``SeedStreams``.

    ``config`` holds ``env_id``, ``env_kwargs``, ``num_threads``, ``seed``, ``segment`` and,
    from RLlib's vector entry point, ``num_envs``.
    """
    import waveglider  # registers the ids in this (worker) process

    waveglider.register_envs()
    if "num_envs" not in config:
        raise ValueError(
            "train.rllib.make_env builds vector envs only: use gym_env_vectorize_mode="
            "VECTOR_ENTRY_POINT (build_config does)"
        )
    kwargs = dict(config.get("env_kwargs") or {})
    kwargs["num_threads"] = int(config.get("num_threads", 1))
    env = gym.make_vec(
        config["env_id"],
        num_envs=int(config["num_envs"]),
        vectorization_mode=gym.VectorizeMode.VECTOR_ENTRY_POINT,
        **kwargs,
    )
    return SeedStreams(env, int(config.get("seed", 0)), int(config.get("segment", 0)))


def on_environment_created(*, env_runner: Any, env_context: Any, **kwargs: Any) -> None:
    """RLlib callback: tells the runner's :class:`SeedStreams` its worker index."""
    wrapper = env_runner.env
    while not isinstance(wrapper, SeedStreams):
        if not hasattr(wrapper, "env"):
            raise TypeError("the EnvRunner's env is not built by train.rllib.make_env")
        wrapper = wrapper.env
    wrapper.worker_index = int(env_context.worker_index or 0)


def register() -> str:
    """Registers :func:`make_env` with Ray (on the driver; Ray ships it to the workers)."""
    from ray.tune.registry import register_env

    register_env(ENV_NAME, make_env)
    return ENV_NAME


def env_spaces(env_id: str, env_kwargs: dict[str, Any] | None = None) -> tuple[Any, Any]:
    """The single observation and action spaces of ``env_id`` with ``env_kwargs``."""
    import waveglider

    waveglider.register_envs()
    kwargs = {**(env_kwargs or {}), "num_threads": 1}
    env = gym.make_vec(
        env_id, num_envs=1, vectorization_mode=gym.VectorizeMode.VECTOR_ENTRY_POINT, **kwargs
    )
    try:
        return env.single_observation_space, env.single_action_space
    finally:
        env.close()


def episode_steps(env_id: str, env_kwargs: dict[str, Any] | None = None) -> int:
    """The episode length (steps) of ``env_id`` with ``env_kwargs``."""
    import waveglider

    waveglider.register_envs()
    spec = gym.spec(env_id)
    for source in (env_kwargs or {}, spec.kwargs):
        if "max_episode_steps" in source:
            return int(source["max_episode_steps"])
    return int(spec.max_episode_steps or 240)


def build_config(
    env_id: str,
    env_kwargs: dict[str, Any] | None = None,
    *,
    num_env_runners: int = 1,
    num_envs_per_runner: int = 8,
    env_threads: int = 1,
    seed: int = 0,
    segment: int = 0,
    hyperparameters: dict[str, Any] | None = None,
) -> Any:
    """The ``PPOConfig`` of a run (new API stack, the Rust batch on every EnvRunner)."""
    from ray.rllib.algorithms.ppo import PPOConfig

    stream_seed(seed, 0, segment)  # a seed out of range fails here, not in the workers
    kwargs = dict(env_kwargs or {})
    threads = int(kwargs.pop("num_threads", env_threads))
    return (
        PPOConfig()
        .api_stack(enable_rl_module_and_learner=True, enable_env_runner_and_connector_v2=True)
        .environment(
            env=register(),
            env_config={
                "env_id": env_id,
                "env_kwargs": kwargs,
                "num_threads": threads,
                "seed": seed,
                "segment": segment,
            },
        )
        .env_runners(
            num_env_runners=num_env_runners,
            num_envs_per_env_runner=num_envs_per_runner,
            num_cpus_per_env_runner=threads,
            gym_env_vectorize_mode=gym.VectorizeMode.VECTOR_ENTRY_POINT,
            # Wait for every runner's samples: with a timeout a slow (loaded) machine would
            # drop them, and what an iteration trains on would depend on the load.
            sample_timeout_s=None,
        )
        .learners(num_learners=0)
        .training(**{**PPO_DEFAULTS, **(hyperparameters or {})})
        .callbacks(on_environment_created=on_environment_created)
        .debugging(seed=rllib_seed(seed, segment))
    )


def module_policy(module: Any, action_space: gym.spaces.Box) -> Any:
    """The RLModule's deterministic action as a harness ``Policy`` (obs batch → actions),
    unsquashed onto the action space as RLlib's module-to-env pipeline does."""
    import torch
    from ray.rllib.core.columns import Columns
    from ray.rllib.utils.spaces.space_utils import unsquash_action

    dist_cls = module.get_inference_action_dist_cls()

    def policy(obs: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            batch = {Columns.OBS: torch.as_tensor(np.asarray(obs, dtype=np.float32))}
            out = module.forward_inference(batch)
            dist = dist_cls.from_logits(out[Columns.ACTION_DIST_INPUTS]).to_deterministic()
            actions = dist.sample().numpy()
        return np.asarray(unsquash_action(actions, action_space), dtype=np.float32)

    return policy


def harness_kwargs(env_id: str, env_kwargs: dict[str, Any]) -> dict[str, Any] | None:
    """Keyword arguments of :func:`train.harness.run` for ``env_id`` with ``env_kwargs``
    (the env's own, without those the harness sets), or None when the harness cannot play
    the id (its vector env is not the Rust batch ``WaveGliderVectorEnv``)."""
    import waveglider

    waveglider.register_envs()
    if gym.spec(env_id).vector_entry_point != "waveglider.vector:WaveGliderVectorEnv":
        return None
    kwargs = dict(env_kwargs)
    for key in ("num_threads", "autoreset_mode", "copy", "render_mode"):
        kwargs.pop(key, None)
    return kwargs


def evaluate_policy(
    policy: Any, env_id: str, env_kwargs: dict[str, Any], *, episodes: int | None = None
) -> dict[str, Any] | None:
    """The harness's summary of ``policy`` on ``env_id``'s held-out set (``episodes`` per sea
    state for the v0 ids, in all for the others; default the set's own), on the id's main
    metric; None when the harness cannot play the id."""
    from train.harness import run_held_out, summarize

    kwargs = harness_kwargs(env_id, env_kwargs)
    if kwargs is None:
        return None
    return summarize(run_held_out(policy, env_id, episodes, num_threads=1, **kwargs))


def init_ray(address: str | None, num_cpus: int | None = None) -> None:
    """Connects to a cluster (``address``: ``HOST:6379`` or ``auto``) or starts a local one.
    The ``train`` package travels to the workers as a runtime-env module; ``waveglider``
    must be installed on every node."""
    import ray

    if ray.is_initialized():
        return
    runtime_env = {"py_modules": [str(Path(__file__).resolve().parent)]}
    if address:
        ray.init(address=address, runtime_env=runtime_env, include_dashboard=False)
    else:
        ray.init(num_cpus=num_cpus, runtime_env=runtime_env, include_dashboard=False)


def lifetime_steps(result: dict[str, Any]) -> int:
    """Env steps sampled so far, from a training result."""
    value = result.get("num_env_steps_sampled_lifetime")
    if value is None:
        value = result["env_runners"]["num_env_steps_sampled_lifetime"]
    return int(value)


def sample_throughput(algo: Any, timesteps_per_runner: int, repeats: int = 3) -> dict[str, Any]:
    """Env steps per second while sampling (no learning): every runner samples
    ``timesteps_per_runner`` steps at once, ``repeats`` times after one warm-up call; the
    best repeat counts."""
    group = algo.env_runner_group
    remote = group.num_remote_env_runners() > 0

    def sample(runner: Any) -> int:
        episodes = runner.sample(num_timesteps=timesteps_per_runner, explore=True)
        return int(sum(len(e) for e in episodes))

    def run() -> int:
        return int(sum(group.foreach_env_runner(sample, local_env_runner=not remote)))

    run()
    rates = []
    for _ in range(repeats):
        start = time.perf_counter()
        steps = run()
        rates.append(steps / (time.perf_counter() - start))
    return {"env_steps_per_s": max(rates), "repeats": rates, "steps_per_call": steps}


def _read_run(run_dir: Path) -> dict[str, Any] | None:
    path = run_dir / "run.json"
    return json.loads(path.read_text()) if path.exists() else None


def _write_run(run_dir: Path, run: dict[str, Any]) -> None:
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "run.json").write_text(json.dumps(run, indent=2) + "\n", encoding="utf-8")


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--env", required=True, help="Gymnasium id, e.g. WaveGliderWings-v0")
    p.add_argument("--env-kwargs", type=json.loads, default={}, help="JSON object of env kwargs")
    p.add_argument("--num-env-runners", type=int, default=1)
    p.add_argument("--num-envs-per-runner", type=int, default=8)
    p.add_argument("--env-threads", type=int, default=1, help="threads of each runner's batch")
    p.add_argument("--timesteps", type=int, default=200_000, help="env steps in total")
    p.add_argument("--seed", type=int, default=None, help="default 0, or the restored run's")
    p.add_argument(
        "--hyperparameters", type=json.loads, default={}, help="JSON: PPOConfig.training kwargs"
    )
    p.add_argument("--out", default=None, help="output folder (default rllib-out)")
    p.add_argument("--address", default=None, help="Ray cluster address (HOST:6379 or auto)")
    p.add_argument("--num-cpus", type=int, default=None, help="CPUs of a local cluster")
    p.add_argument("--restore", default=None, help="checkpoint folder to continue from")
    p.add_argument("--checkpoint-every", type=int, default=10, help="iterations (0: end only)")
    p.add_argument(
        "--eval-episodes",
        type=int,
        default=4,
        help="held-out episodes: per sea state for the v0 ids, in all for the others (0: none)",
    )
    p.add_argument(
        "--measure-throughput",
        action="store_true",
        help="measure env steps/s while sampling and exit (no training)",
    )
    p.add_argument("--throughput-steps", type=int, default=4096, help="steps per runner")
    args = p.parse_args(argv)
    if not isinstance(args.env_kwargs, dict) or not isinstance(args.hyperparameters, dict):
        p.error("--env-kwargs and --hyperparameters take JSON objects")
    return args


def main(argv: list[str] | None = None) -> dict[str, Any]:
    args = parse_args(argv)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    init_ray(args.address, args.num_cpus)
    previous: dict[str, Any] | None = None
    segment = 0
    if args.restore:
        ckpt = Path(args.restore).resolve()
        previous = _read_run(ckpt.parent.parent)
        if previous is not None:
            if (previous["env_id"], previous["env_kwargs"]) != (args.env, args.env_kwargs):
                sys.exit(
                    f"--restore: the checkpoint trained {previous['env_id']} with "
                    f"{previous['env_kwargs']}, not {args.env} with {args.env_kwargs}"
                )
            if args.seed is not None and args.seed != previous["seed"]:
                sys.exit(f"--restore: the run has seed {previous['seed']}, not {args.seed}")
            args.seed = previous["seed"]
            segment = len(previous["segments"])
        else:
            segment = 1  # no record of the run: at least not the first segment's streams
    if args.seed is None:
        args.seed = 0
    out = Path(args.out or (ckpt.parent.parent if args.restore else "rllib-out"))
    config = build_config(
        args.env,
        args.env_kwargs,
        num_env_runners=args.num_env_runners,
        num_envs_per_runner=args.num_envs_per_runner,
        env_threads=args.env_threads,
        seed=args.seed,
        segment=segment,
        hyperparameters=args.hyperparameters,
    )
    algo = config.build_algo()
    try:
        if args.measure_throughput:
            result = {
                "env_id": args.env,
                "num_env_runners": args.num_env_runners,
                "num_envs_per_runner": args.num_envs_per_runner,
                "env_threads": args.env_threads,
                **sample_throughput(algo, args.throughput_steps),
            }
            print(json.dumps(result))
            return result
        return _train(args, algo, out, previous, segment)
    finally:
        algo.stop()


def _train(
    args: argparse.Namespace, algo: Any, out: Path, previous: dict[str, Any] | None, segment: int
) -> dict[str, Any]:
    import ray

    obs_space, action_space = env_spaces(args.env, args.env_kwargs)
    run = previous or {
        "env_id": args.env,
        "env_kwargs": args.env_kwargs,
        "algorithm": ALGORITHM,
        "seed": args.seed,
        "observation_shape": list(obs_space.shape),
        "action_shape": list(action_space.shape),
        "segments": [],
        "checkpoints": [],
    }
    run.update(
        timesteps=args.timesteps,
        hyperparameters={**PPO_DEFAULTS, **args.hyperparameters},
        num_env_runners=args.num_env_runners,
        num_envs_per_runner=args.num_envs_per_runner,
        env_threads=args.env_threads,
        ray_version=ray.__version__,
    )
    steps = 0
    if args.restore:
        algo.restore_from_path(str(Path(args.restore).resolve()))
    iteration = int(algo.iteration)

    def checkpoint() -> None:
        path = algo.save_to_path(str((out / "checkpoints" / f"iter_{iteration:06d}").resolve()))
        run["checkpoints"].append({"path": str(path), "iteration": iteration, "timesteps": steps})
        _write_run(out, run)

    while True:
        result = algo.train()
        iteration = int(algo.iteration)
        steps = lifetime_steps(result)
        ret = result.get("env_runners", {}).get("episode_return_mean", float("nan"))
        print(f"iteration {iteration}: {steps} env steps, episode return {ret:.3f}", flush=True)
        done = steps >= args.timesteps
        if done or (args.checkpoint_every and iteration % args.checkpoint_every == 0):
            checkpoint()
        if done:
            break
    run["segments"].append(
        {
            "segment": segment,
            "restored_from": args.restore,
            "iteration": iteration,
            "timesteps": steps,
        }
    )
    run["timesteps_sampled"] = steps
    run.pop("evaluation", None)
    if args.eval_episodes > 0:
        policy = module_policy(algo.get_module(), action_space)
        summary = evaluate_policy(policy, args.env, args.env_kwargs, episodes=args.eval_episodes)
        if summary is None:
            print(f"note: the harness does not evaluate {args.env}; skipped")
        else:
            import waveglider
            from train.harness import held_out

            per = "episodes_per_sea" if held_out(args.env).sea_states else "episodes"
            run["evaluation"] = {"iteration": iteration, per: args.eval_episodes}
            run["evaluation"].update(summary)
            print(
                f"evaluation: {waveglider.spec(args.env)['metric']} {summary['metric']:+.4f}, "
                f"ci95 [{summary['ci95'][0]:+.4f}, {summary['ci95'][1]:+.4f}]"
            )
    _write_run(out, run)
    return run


if __name__ == "__main__":
    main()
