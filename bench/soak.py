"""Long-run stability: batched env steps with the resident memory watched.

    python bench/soak.py [--steps 10000000] [--num-envs 256] [--threads 2] [--json out.json]

Steps a ``WaveGliderVectorEnv`` (random actions, autoreset) for ``--steps`` env steps, reads
the process's resident set size (RSS) after a warm-up and at the end, and fails (exit 1) when
it grew by more than 1 %, or when an observation or reward was ever non-finite. 10⁷ steps take
about 50 minutes on a 2-core machine (3,400 env steps/s); this is opt-in, not part of CI.
"""

from __future__ import annotations

import argparse
import json
import resource
import sys
import time

import numpy as np

from waveglider.vector import WaveGliderVectorEnv


def rss_bytes() -> int:
    """Current resident set size, from /proc (Linux), else the peak from getrusage."""
    try:
        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[1])
        return pages * resource.getpagesize()
    except OSError:
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=10_000_000, help="env steps in total")
    p.add_argument("--num-envs", type=int, default=256)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--json", help="write the result here")
    args = p.parse_args(argv)
    venv = WaveGliderVectorEnv(args.num_envs, num_threads=args.threads)
    venv.reset(seed=0)
    rng = np.random.default_rng(0)
    calls = max(1, args.steps // args.num_envs)
    warmup = max(1, calls // 20)
    start_rss = None
    start = time.perf_counter()
    finite = True
    for k in range(calls):
        if k == warmup:
            start_rss = rss_bytes()
        actions = rng.uniform(-1.2, 1.2, (args.num_envs, 3)).astype(np.float32)
        obs, rewards, *_ = venv.step(actions)
        finite &= bool(np.isfinite(obs).all() and np.isfinite(rewards).all())
        if k % max(1, calls // 20) == 0:
            print(f"{k * args.num_envs:>12,} steps  RSS {rss_bytes() / 2**20:8.1f} MiB", flush=True)
    end_rss = rss_bytes()
    elapsed = time.perf_counter() - start
    start_rss = start_rss or end_rss
    growth = (end_rss - start_rss) / start_rss
    result = {
        "env_steps": calls * args.num_envs,
        "seconds": elapsed,
        "env_steps_per_s": calls * args.num_envs / elapsed,
        "rss_start_mib": start_rss / 2**20,
        "rss_end_mib": end_rss / 2**20,
        "rss_growth": growth,
        "all_finite": finite,
    }
    print(json.dumps(result, indent=2))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
    return 0 if finite and growth <= 0.01 else 1


if __name__ == "__main__":
    sys.exit(main())
