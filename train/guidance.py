"""Tuning of the classical controllers of the irregular-sea ids on seeds disjoint from the
held-out set.

The controllers are the package's (:mod:`waveglider.controllers`, gains
:class:`~waveglider.controllers.GuidanceGains`): :func:`~waveglider.controllers.transit`
(``WaveGlider-v1``, ``WaveGliderWings-v1``: stops scheduled on the sensed heave and pitch
rates, a constant or speed-dependent thrust), :func:`~waveglider.controllers.waypoint`
(``WaveGliderWaypoint-v0``: line-of-sight guidance of the course over ground) and
:func:`~waveglider.controllers.station` (``WaveGliderStation-v0``: line of sight with a
speed command ramping outside a dead band).

Tuning (``python -m train.guidance --out DIR``): a seeded random search over the gains (60 %
of the budget) followed by a coordinate refinement, every candidate scored by its mean episode
reward — the objective the learners get — on the tuning seeds ``harness.TUNING_SEED`` …;
the number of evaluations and the time are stored with the gains.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np

from train import harness
from train.controllers import search
from waveglider.controllers import CONTROLLERS, action_table, controller_policy, task_kind
from waveglider.controllers import GuidanceGains as Gains

# The search space per task kind: (gain, low, high); the thrust ranges only where there is a
# propeller.
STOPS = [("base_deg", 5.0, 60.0), ("heave_deg_per_m_s", -60.0, 60.0)]
STOPS += [("pitch_rate_deg_per_rad_s", -60.0, 60.0)]
THRUST = [("thrust_n", 0.0, 2.0), ("thrust_per_speed_n_s_m", 0.0, 4.0)]
STEERING = [("kp", 0.2, 4.0), ("kd_s", -2.0, 4.0), ("crab", 0.0, 1.0)]
SPACES = {
    "Transit": STOPS,
    "Waypoint": STOPS + STEERING,
    "Station": STOPS + STEERING + [("dead_band_m", 0.0, 8.0), ("ramp_m", 1.0, 15.0)],
}


def has_propeller(env_id: str) -> bool:
    return any(name == "thrust" for name, _, _ in action_table(env_id))


def search_space(env_id: str) -> list[tuple[str, float, float]]:
    space = list(SPACES[task_kind(env_id)])
    return space + (THRUST if has_propeller(env_id) else [])


def score(env_id: str, g: Gains, episodes: int) -> float:
    """Mean episode reward on the tuning seeds."""
    stats = harness.run(controller_policy(env_id, g), env_id, episodes, seed=harness.TUNING_SEED)
    return float(np.mean([e.reward for e in stats]))


def tune(env_id: str, budget: int, episodes: int, seed: int = 0, start: Gains | None = None):
    """:func:`train.controllers.search` from ``start`` (scored first) on the tuning seeds.
    Returns (best gains, its tuning score, evaluations used)."""
    objective = lambda g: score(env_id, g, episodes)
    return search(objective, start or Gains(), search_space(env_id), budget, seed, True)


TUNING = {
    # id: (evaluations, tuning episodes per evaluation)
    "WaveGliderWings-v1": (60, 16),
    "WaveGlider-v1": (60, 16),
    "WaveGliderWaypoint-v0": (40, 8),
    "WaveGliderStation-v0": (40, 8),
}
"""The search budget of each id (episodes are 60 s for transit, 600 s waypoints, 240 s
station)."""

START = {
    "Transit": Gains(base_deg=30.0),
    "Waypoint": Gains(base_deg=30.0, thrust_n=0.5, kp=1.0, kd_s=1.0),
    "Station": Gains(base_deg=30.0, thrust_n=0.5, kp=1.0, kd_s=1.0),
}
"""Where each search starts: an engineer's first guess."""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Tune the irregular-sea controllers.")
    parser.add_argument("--out", type=Path, default=Path("train-out"))
    parser.add_argument("--env", action="append", help="id(s) to tune (default: all four)")
    parser.add_argument("--budget-scale", type=float, default=1.0)
    args = parser.parse_args(argv)
    path = args.out / "guidance.json"
    result = json.loads(path.read_text()) if path.exists() else {}
    for env_id in args.env or list(TUNING):
        budget, episodes = TUNING[env_id]
        budget = max(2, int(budget * args.budget_scale))
        started = time.perf_counter()
        kind = task_kind(env_id)
        gains, tuned, used = tune(env_id, budget, episodes, start=START[kind])
        result[env_id] = {
            "controller": CONTROLLERS[kind].__name__,
            "gains": asdict(gains),
            "tuning_reward": tuned,
            "evaluations": used,
            "episodes_per_evaluation": episodes,
            "tuning_seeds": [harness.TUNING_SEED, harness.TUNING_SEED + episodes - 1],
            "tuning_s": round(time.perf_counter() - started, 1),
        }
        print(f"{env_id}: reward {tuned:.3f} after {used} evaluations; {asdict(gains)}", flush=True)
        args.out.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
