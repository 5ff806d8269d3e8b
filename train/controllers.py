"""Tuning of the classical controllers of the v0 tasks on training seas only, and the
generic gain search the irregular-sea tuning (:mod:`train.guidance`) uses too.

The controllers themselves are the package's (:mod:`waveglider.controllers`): the heading
hold :func:`~waveglider.controllers.heading_hold` — PD on the heading error and the yaw rate
through unequal stop limits, optionally with a wave-phase schedule of the base limit and,
with the propeller (``WaveGlider-v0``), a constant or speed-dependent thrust.

Tuning (``python -m train.controllers --out DIR``): a seeded random search over the
parameters followed by a coordinate refinement, every candidate evaluated on the *training*
seas (their own seed, their own episode seeds, both disjoint from the held-out protocol of
:mod:`train.harness`); the number of evaluations is reported with the result.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from train.harness import V0_HELD_OUT, held_out_sea_states, run, sea_summary
from waveglider.controllers import HeadingHoldGains as Gains
from waveglider.controllers import heading_hold_policy as policy_of

TRAINING_SEA_SEED = 314_159
"""Seed of the tuning sea states (the held-out ones use ``harness.SEA_STATE_SEED``)."""
TRAINING_EPISODE_SEED = 400_000
"""Episode seeds of the tuning runs (the held-out ones start at 900 000)."""


def training_sea_states(count: int = 6) -> list[dict[str, float]]:
    """Sea states from the task's ranges with a seed of their own (for tuning only)."""
    return held_out_sea_states(count, seed=TRAINING_SEA_SEED)


# The search space: (field, low, high) for each kind of controller.
SPACES = {
    "heading_hold": [
        ("base_deg", 5, 40),
        ("kp_deg_per_rad", -300, 300),
        ("kd_deg_per_rad_s", -300, 300),
    ],
    "heading_hold_wave_phase": [
        ("base_deg", 5, 40),
        ("kp_deg_per_rad", -300, 300),
        ("kd_deg_per_rad_s", -300, 300),
        ("schedule_deg", 0, 20),
        ("schedule_phase_rad", -math.pi, math.pi),
    ],
}


def env_of(propeller: bool) -> str:
    """The v0 id with (``WaveGlider-v0``) or without (``WaveGliderWings-v0``) the propeller."""
    return "WaveGlider-v0" if propeller else "WaveGliderWings-v0"


def score(g: Gains, propeller: bool, seas, episodes: int) -> tuple[float, dict]:
    stats = run(
        policy_of(g, propeller), env_of(propeller), episodes, seas=seas, seed=TRAINING_EPISODE_SEED
    )
    s = sea_summary(stats)
    return (s["reward"] if propeller else s["mean_speed_m_s"]), s


def search(
    objective,
    start,
    space,
    budget: int,
    seed: int = 0,
    score_start: bool = False,
    random_fraction: float = 0.6,
):
    """Maximises ``objective(gains)`` over the dataclass ``start``'s fields named in
    ``space`` ((field, low, high) triples): a seeded random search (``random_fraction`` of the
    budget; the start point itself is its first candidate when ``score_start``), then a coordinate
    refinement from the best point found, halving the step whenever a sweep finds nothing
    better. Returns (best gains, its score, evaluations used)."""
    rng = np.random.default_rng(seed)
    best, best_score, used = start, -math.inf, 0
    if score_start:
        best_score, used = objective(start), 1
    for _ in range(int(budget * random_fraction) - used):
        g = replace(start, **{f: float(rng.uniform(lo, hi)) for f, lo, hi in space})
        s = objective(g)
        used += 1
        if s > best_score:
            best, best_score = g, s
    step = 0.25
    while used < budget:
        improved = False
        for f, lo, hi in space:
            for sign in (1, -1):
                if used >= budget:
                    break
                value = float(np.clip(getattr(best, f) + sign * step * (hi - lo), lo, hi))
                g = replace(best, **{f: value})
                s = objective(g)
                used += 1
                if s > best_score:
                    best, best_score, improved = g, s, True
        if not improved:
            step /= 2
    return best, best_score, used


def tune(kind: str, propeller: bool, budget: int, seed: int = 0, episodes: int = 2):
    """The search of :func:`search` on the training seas. Returns (best gains, its training
    score, evaluations used)."""
    space = list(SPACES[kind])
    if propeller:
        space += [("thrust_n", 0.0, 2.0), ("thrust_per_speed_n_s_m", 0.0, 4.0)]
    seas = training_sea_states()
    return search(lambda g: score(g, propeller, seas, episodes)[0], Gains(), space, budget, seed)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Tune and evaluate the classical controllers.")
    parser.add_argument("--out", type=Path, default=Path("train-out"))
    parser.add_argument("--budget", type=int, default=100, help="evaluations per controller")
    parser.add_argument("--episodes", type=int, default=4, help="held-out episodes per sea")
    args = parser.parse_args(argv)
    held_out = V0_HELD_OUT.seas()
    result = {}
    for env_id, propeller in (("WaveGliderWings-v0", False), ("WaveGlider-v0", True)):
        for kind in SPACES:
            started = time.perf_counter()
            gains, train_score, used = tune(kind, propeller, args.budget)
            stats = sea_summary(
                run(policy_of(gains, propeller), env_id, args.episodes, seas=held_out)
            )
            name = kind + ("_propeller" if propeller else "")
            result.setdefault(env_id, {})[name] = {
                **stats,
                "gains": asdict(gains),
                "training_score": train_score,
                "evaluations": used,
                "tuning_s": round(time.perf_counter() - started, 1),
            }
            print(
                f"{env_id} {name}: {stats['mean_speed_m_s']:.3f} m/s "
                f"[{stats['ci95'][0]:.3f}, {stats['ci95'][1]:.3f}], reward {stats['reward']:.2f}, "
                f"{used} evaluations; {asdict(gains)}",
                flush=True,
            )
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "controllers.json").write_text(json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
