"""A seeded random search of an algorithm's hyperparameters on one id, scored on the tuning
seeds (never the held-out ones).

    python -m train.search --env WaveGliderWings-v1 --algo ppo --trials 6 --timesteps 100000
        [--jobs 2] [--out search-out]

Each trial trains ``--timesteps`` steps with one env thread and one torch thread, then plays
its deterministic policy on the tuning episodes (``train.harness.TUNING_SEED`` …) and is
scored by the mean episode reward. ``DIR/search.json`` lists every trial with its
hyperparameters and score, best first; the winner's entry is what ``train/hyperparams/`` holds
(copy it there by hand: a search result is a decision to review, not to apply blindly).
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

SPACES: dict[str, dict[str, list[Any]]] = {
    "ppo": {
        "learning_rate": [1e-4, 3e-4, 1e-3],
        "n_steps": [128, 256, 512],
        "gamma": [0.98, 0.99, 0.995],
        "gae_lambda": [0.9, 0.95, 0.98],
        "ent_coef": [0.0, 0.001, 0.01],
        "net_arch": [[64, 64], [128, 128]],
    },
    "sac": {
        "learning_rate": [1e-4, 3e-4, 1e-3],
        "batch_size": [128, 256],
        "gamma": [0.98, 0.99, 0.995],
        "tau": [0.005, 0.02],
        "train_freq": [1, 4],
        "net_arch": [[64, 64], [256, 256]],
    },
}
"""The values each trial draws from (the first trial is the id's current entry)."""

SCORE_EPISODES = 16


def draw(algo: str, rng: np.random.Generator) -> dict[str, Any]:
    values = {k: v[int(rng.integers(len(v)))] for k, v in SPACES[algo].items()}
    arch = values.pop("net_arch")
    return {**values, "policy_kwargs": {"net_arch": arch}}


def trial(args: tuple[str, str, int, int, dict[str, Any], str, int]) -> dict[str, Any]:
    """Trains one trial and scores it (run in a worker process)."""
    from train import harness
    from train.config import TrainConfig
    from train.train import train

    env_id, algo, timesteps, seed, hyper, out, index = args
    config = TrainConfig(
        env_id=env_id,
        algo=algo,
        timesteps=timesteps,
        seed=seed,
        env_threads=1,
        eval_freq=0,
        checkpoint_freq=0,
        out=out,
        name=f"trial_{index:02d}",
        progress=False,
        hyperparameters=hyper,
    )
    started = time.perf_counter()
    run_dir = train(config)
    stats = harness.run(
        harness.load_policy(run_dir),
        env_id,
        SCORE_EPISODES,
        seed=harness.TUNING_SEED,
        num_threads=1,
    )
    summary = harness.summarize(stats)
    return {
        "trial": index,
        "hyperparameters": hyper,
        "tuning_reward": float(np.mean([e.reward for e in stats])),
        "tuning_metric": summary["metric"],
        "seconds": round(time.perf_counter() - started, 1),
    }


def main(argv: list[str] | None = None) -> int:
    from train.config import algorithm_kwargs, zoo_entry

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--env", required=True)
    p.add_argument("--algo", choices=sorted(SPACES), default="ppo")
    p.add_argument("--trials", type=int, default=6)
    p.add_argument("--timesteps", type=int, default=100_000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--out", type=Path, default=Path("search-out"))
    args = p.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    current = algorithm_kwargs(zoo_entry(args.algo, args.env))
    candidates = [current] + [draw(args.algo, rng) for _ in range(args.trials - 1)]
    out = args.out / f"{args.algo}_{args.env}"
    jobs = [
        (args.env, args.algo, args.timesteps, args.seed, hyper, str(out), k)
        for k, hyper in enumerate(candidates)
    ]
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        results = []
        for r in pool.map(trial, jobs):
            results.append(r)
            print(
                f"trial {r['trial']}: reward {r['tuning_reward']:.3f}, metric "
                f"{r['tuning_metric']:.4f} ({r['seconds']:.0f} s) {r['hyperparameters']}",
                flush=True,
            )
    results.sort(key=lambda r: -r["tuning_reward"])
    report = {
        "env_id": args.env,
        "algorithm": args.algo,
        "timesteps_per_trial": args.timesteps,
        "seed": args.seed,
        "score": f"mean reward of {SCORE_EPISODES} tuning episodes (seeds from 400 000)",
        "trials": results,
    }
    out.mkdir(parents=True, exist_ok=True)
    (out / "search.json").write_text(json.dumps(report, indent=1) + "\n")
    print(f"best: trial {results[0]['trial']} {results[0]['hyperparameters']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
