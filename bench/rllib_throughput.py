"""RLlib sampling throughput on the Rust batch:
``python bench/rllib_throughput.py [--env WaveGlider-v0] [--runners 1,2] [--envs 8]``.

For each number of env runners, builds the PPO algorithm of :mod:`train.rllib` on a local
cluster (``--num-cpus``, default: the machine's) and reports env steps per second while
sampling (exploration on, no learning; best of three calls after a warm-up), beside the
rate of one Rust batch of the same size stepped directly on one thread with random actions
(the ceiling of one runner). Prints a Markdown table; ``--json F`` also writes the numbers.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np

from train import rllib


def batch_rate(env_id: str, num_envs: int, steps: int = 512) -> float:
    """Env steps per second of the bare Rust batch (one thread, random actions)."""
    import gymnasium as gym

    import waveglider

    waveglider.register_envs()
    env = gym.make_vec(
        env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", num_threads=1
    )
    env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, *env.action_space.shape))
    actions = actions.astype(np.float32)
    start = time.perf_counter()
    for a in actions:
        env.step(a)
    return steps * num_envs / (time.perf_counter() - start)


def main(argv: list[str] | None = None) -> list[dict]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--env", default="WaveGlider-v0")
    p.add_argument("--runners", default="1,2", help="comma list of env-runner counts")
    p.add_argument("--envs", type=int, default=8, help="envs per runner")
    p.add_argument("--steps", type=int, default=4096, help="steps per runner and call")
    p.add_argument("--num-cpus", type=int, default=None)
    p.add_argument("--address", default=None)
    p.add_argument("--json", default=None)
    args = p.parse_args(argv)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    rllib.init_ray(args.address, args.num_cpus)
    rows = []
    for runners in (int(v) for v in args.runners.split(",")):
        algo = rllib.build_config(
            args.env, num_env_runners=runners, num_envs_per_runner=args.envs
        ).build_algo()
        try:
            rows.append({"env_runners": runners, **rllib.sample_throughput(algo, args.steps)})
        finally:
            algo.stop()
    direct = batch_rate(args.env, args.envs)
    print(f"{args.env}, {args.envs} envs per runner, 1 batch thread per runner\n")
    print("| env runners | env steps/s while sampling |")
    print("|---|---|")
    for row in rows:
        print(f"| {row['env_runners']} | {row['env_steps_per_s']:,.0f} |")
    print(f"| (bare Rust batch, 1 thread) | {direct:,.0f} |")
    if args.json:
        Path(args.json).write_text(json.dumps({"rows": rows, "bare_batch": direct}, indent=2))
    return rows


if __name__ == "__main__":
    main()
