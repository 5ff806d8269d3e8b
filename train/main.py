"""The project's main job: evaluate the committed models and the tuned classical controllers on
every id's held-out set, train a short budget on one id, print the tables.

    python -m train.main [--out DIR] [--train-env ID] [--timesteps N] [--long]

Default (about 10 minutes on a 2-core machine): ``train.evaluate`` of the committed
``train/results`` on all six ids into ``DIR`` (default ``train-out``), then PPO on
``WaveGliderWings-v1`` for 100 000 steps into ``DIR/<run>``, scored on the same held-out
episodes beside the committed model of that id (``DIR/short_run.json``).

``--long`` instead trains every committed model again with its recorded budget and seed (the
v0 runs 1 000 000 and 600 000 steps, the others ``n_timesteps`` of
``train/hyperparams/ppo.yml``; about 75 minutes) into ``DIR`` and evaluates those. Training is
deterministic for a given seed, so ``--long`` reproduces the committed models. The committed
``train/results`` are never written unless ``--out train/results`` is given.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from train import episodes as task_episodes
from train import evaluate
from train.config import TrainConfig, zoo_entry
from train.train import train

V0_BUDGETS = {"ppo_wings": 1_000_000, "ppo_propeller": 600_000}
"""The committed v0 runs' budgets (their run.json)."""

SHORT_ENV = "WaveGliderWings-v1"
SHORT_TIMESTEPS = 100_000


def long_configs(out: str, seed: int, progress: bool) -> list[TrainConfig]:
    """The configurations of every committed model."""
    configs = [
        TrainConfig(
            propeller=run.endswith("propeller"),
            timesteps=steps,
            seed=seed,
            out=out,
            progress=progress,
        )
        for run, steps in V0_BUDGETS.items()
    ]
    for env_id in task_episodes.TASK_IDS:
        zoo = zoo_entry("ppo", env_id)
        configs.append(
            TrainConfig(
                env_id=env_id,
                timesteps=int(zoo["n_timesteps"]),
                num_envs=int(zoo["n_envs"]),
                env_threads=1,
                eval_freq=100_000,
                checkpoint_freq=0,
                seed=seed,
                out=out,
                progress=progress,
            )
        )
    return configs


def short_run(args: argparse.Namespace) -> dict:
    """Trains the short budget and scores it beside the committed model of its id."""
    config = TrainConfig(
        env_id=args.train_env,
        timesteps=args.timesteps,
        eval_freq=0,
        checkpoint_freq=0,
        seed=args.seed,
        out=args.out,
        progress=args.progress,
    )
    print(f"training {config.run_name} on {args.train_env}: {args.timesteps:,} steps", flush=True)
    started = time.perf_counter()
    run_dir = train(config)
    took = time.perf_counter() - started
    stats = task_episodes.run(
        evaluate.load_policy(run_dir),
        args.train_env,
        evaluate.HELD_OUT_EPISODES[args.train_env],
    )
    short = task_episodes.summarize(stats)
    result = {
        "env_id": args.train_env,
        "run": config.run_name,
        "timesteps": args.timesteps,
        "training_s": round(took, 1),
        "metric": short["metric"],
        "ci95": short["ci95"],
    }
    (Path(args.out) / "short_run.json").write_text(json.dumps(result, indent=1) + "\n")
    return result


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--long", action="store_true", help="train every committed model again")
    p.add_argument("--out", default="train-out", help="output folder")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--train-env", default=SHORT_ENV, choices=task_episodes.TASK_IDS)
    p.add_argument("--timesteps", type=int, default=SHORT_TIMESTEPS)
    p.add_argument("--no-progress", dest="progress", action="store_false")
    args = p.parse_args(argv)
    Path(args.out).mkdir(parents=True, exist_ok=True)
    if args.long:
        for config in long_configs(args.out, args.seed, args.progress):
            print(f"training {config.run_name}: {config.timesteps:,} steps", flush=True)
            train(config)
        evaluate.main(["--out", args.out, "--models", args.out])
        return
    summary = evaluate.main(["--out", args.out])
    result = short_run(args)
    committed = summary["envs"][args.train_env]
    print(
        f"short run {result['run']} ({result['timesteps']:,} steps, {result['training_s']:.0f} s):"
        f" {result['metric']:.4f} [{result['ci95'][0]:.4f}, {result['ci95'][1]:.4f}] on"
        f" {args.train_env}; committed best learned {committed.get('best_learned')}:"
        f" {committed['policies'].get(committed.get('best_learned'), {}).get('metric', float('nan')):.4f},"
        f" best classical {committed.get('best_classical')}:"
        f" {committed['policies'][committed['best_classical']]['metric']:.4f}"
    )


if __name__ == "__main__":
    main()
