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

The fast ids (``WaveGlider-v2``, ``WaveGliderWings-v2``, ``WaveGliderWaypoint-v1``,
``WaveGliderStation-v1``) are tuned in two stages on 32–64 tuning episodes per evaluation:
the plain law first (in wider steering and thrust ranges than the first ids', so that the best
gains are not on the bounds), then, from its best gains, the wave-aware law — the same law
with the heave and pitch accelerations in the stop schedule, played on the env built with
``motion_history=1`` (:data:`WAVE_KWARGS`). The entry keeps both: ``gains`` (the second
stage's best, whose space holds the plain law at zero acceleration gains, so it never scores
below the first on the tuning seeds; named ``<law>_wave`` where it kept an acceleration gain,
``<law>`` where it found no use for them and only retuned the rate gains) and ``plain_gains``
(``<law>_plain``, the first stage's best).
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


# The fast ids' spaces: steering and thrust ranges wide enough that the best gains are inside.
FAST_STEERING = [("kp", 0.2, 12.0), ("kd_s", -2.0, 10.0), ("crab", 0.0, 1.0)]
FAST_THRUST = [("thrust_n", 0.0, 2.0), ("thrust_per_speed_n_s_m", 0.0, 12.0)]
FAST_SPACES = {
    "Transit": STOPS,
    "Waypoint": STOPS + FAST_STEERING,
    "Station": STOPS + FAST_STEERING + [("dead_band_m", 0.0, 8.0), ("ramp_m", 0.2, 25.0)],
}
# The tethered glider's spaces: its stops reach 40°, its thruster 20 N, its float's
# distances to a goal are the same tasks'.
TETHERED_STOPS = [("base_deg", 5.0, 40.0), ("heave_deg_per_m_s", -40.0, 40.0)]
TETHERED_STOPS += [("pitch_rate_deg_per_rad_s", -40.0, 40.0)]
TETHERED_THRUST = [("thrust_n", 0.0, 20.0), ("thrust_per_speed_n_s_m", 0.0, 40.0)]
# Its goal tasks steer on the autopilot: the law sets only the heading offset's crab weight.
TETHERED_SPACES = {
    "Transit": TETHERED_STOPS,
    "Waypoint": [*TETHERED_STOPS, ("crab", 0.0, 1.0)],
    "Station": [
        *TETHERED_STOPS,
        ("crab", 0.0, 1.0),
        ("dead_band_m", 0.0, 8.0),
        ("ramp_m", 0.2, 25.0),
    ],
}
WAVE = [("heave_accel_deg_per_m_s2", -12.0, 12.0), ("pitch_accel_deg_per_rad_s2", -25.0, 25.0)]
"""The wave-aware law's own gains. The second stage searches them with the stop schedule's
other gains, mostly by coordinate steps from the plain law's best (20 % random draws)."""
WAVE_KWARGS = {"motion_history": 1}
"""The env arguments the wave-aware law is played with (it reads the last step's rates)."""


def has_propeller(env_id: str) -> bool:
    return any(name == "thrust" for name, _, _ in action_table(env_id))


def search_space(env_id: str) -> list[tuple[str, float, float]]:
    if env_id in TETHERED:
        space = list(TETHERED_SPACES[task_kind(env_id)])
        return space + (TETHERED_THRUST if has_propeller(env_id) else [])
    fast = env_id in FAST
    space = list((FAST_SPACES if fast else SPACES)[task_kind(env_id)])
    return space + ((FAST_THRUST if fast else THRUST) if has_propeller(env_id) else [])


def score(env_id: str, g: Gains, episodes: int) -> float:
    """Mean episode reward on the tuning seeds (the wave-aware law on the env with
    :data:`WAVE_KWARGS`)."""
    kwargs = WAVE_KWARGS if g.needs_history else {}
    policy = controller_policy(env_id, g)
    stats = harness.run(policy, env_id, episodes, seed=harness.TUNING_SEED, **kwargs)
    return float(np.mean([e.reward for e in stats]))


def tune(
    env_id: str,
    budget: int,
    episodes: int,
    seed: int = 0,
    start: Gains | None = None,
    space: list[tuple[str, float, float]] | None = None,
    random_fraction: float = 0.6,
):
    """:func:`train.controllers.search` from ``start`` (scored first) on the tuning seeds, in
    ``space`` (default the id's :func:`search_space`). Returns (best gains, its tuning score,
    evaluations used)."""
    objective = lambda g: score(env_id, g, episodes)
    space = space or search_space(env_id)
    return search(objective, start or Gains(), space, budget, seed, True, random_fraction)


TUNING = {
    # id: (evaluations, tuning episodes per evaluation)
    "WaveGliderWings-v1": (60, 16),
    "WaveGlider-v1": (60, 16),
    "WaveGliderWaypoint-v0": (40, 8),
    "WaveGliderStation-v0": (40, 8),
}
"""The search budget of each first id (episodes are 60 s for transit, 600 s waypoints, 240 s
station)."""

FAST = {
    # id: (plain-law evaluations, wave-aware evaluations, tuning episodes per evaluation)
    "WaveGliderWings-v2": (80, 40, 64),
    "WaveGlider-v2": (80, 40, 64),
    "WaveGliderWaypoint-v1": (60, 30, 32),
    "WaveGliderStation-v1": (60, 30, 32),
}
"""The two-stage search budget of each fast id (transit 60 s, waypoints 1200 s, station
240 s)."""

TETHERED = {
    # id: (plain-law evaluations, wave-aware evaluations, tuning episodes per evaluation)
    "WaveGliderTethered-v0": (80, 40, 64),
    "WaveGliderTetheredWaypoint-v0": (30, 10, 16),
    "WaveGliderTetheredStation-v0": (60, 30, 32),
}
"""The tethered glider's ids, tuned in the fast ids' two stages: transit and station with
their budgets, waypoints with 40 evaluations on half the episodes (1200 s each at about 1.7×
the fast ids' cost per step; its space is smaller, the autopilot steering)."""

START = {
    "Transit": Gains(base_deg=30.0),
    "Waypoint": Gains(base_deg=30.0, thrust_n=0.5, kp=1.0, kd_s=1.0),
    "Station": Gains(base_deg=30.0, thrust_n=0.5, kp=1.0, kd_s=1.0),
}
"""Where each search starts: an engineer's first guess."""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Tune the irregular-sea controllers.")
    parser.add_argument("--out", type=Path, default=Path("train-out"))
    parser.add_argument(
        "--env", action="append", help="id(s) to tune (default: the first ids and the fast ids)"
    )
    parser.add_argument("--budget-scale", type=float, default=1.0)
    args = parser.parse_args(argv)
    path = args.out / "guidance.json"
    result = json.loads(path.read_text()) if path.exists() else {}
    for env_id in args.env or [*TUNING, *FAST]:
        if env_id in FAST or env_id in TETHERED:
            result[env_id] = tune_fast(env_id, args.budget_scale)
            args.out.mkdir(parents=True, exist_ok=True)
            path.write_text(json.dumps(result, indent=1) + "\n")
            continue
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


def tune_fast(env_id: str, budget_scale: float = 1.0) -> dict:
    """The two-stage tuning of a fast id (:data:`FAST`): the plain law, then the wave-aware law
    from its best gains. Returns the ``guidance.json`` entry."""
    plain_budget, wave_budget, episodes = {**FAST, **TETHERED}[env_id]
    kind = task_kind(env_id)
    law = CONTROLLERS[kind].__name__
    started = time.perf_counter()
    plain, plain_score, plain_used = tune(
        env_id, max(2, int(plain_budget * budget_scale)), episodes, start=START[kind]
    )
    print(f"{env_id} plain: reward {plain_score:.3f} after {plain_used}; {asdict(plain)}")
    space = [*(TETHERED_STOPS if env_id in TETHERED else STOPS), *WAVE]
    budget = max(2, int(wave_budget * budget_scale))
    wave, wave_score, wave_used = tune(env_id, budget, episodes, 1, plain, space, 0.2)
    print(f"{env_id} wave: reward {wave_score:.3f} after {wave_used}; {asdict(wave)}", flush=True)
    return {
        # `*_wave` only where the second stage kept an acceleration gain; otherwise it is the
        # plain law with its schedule tuned further.
        "controller": law + ("_wave" if wave.needs_history else ""),
        "gains": asdict(wave),
        "env_kwargs": WAVE_KWARGS if wave.needs_history else {},
        "tuning_reward": wave_score,
        "evaluations": plain_used + wave_used,
        "episodes_per_evaluation": episodes,
        "tuning_seeds": [harness.TUNING_SEED, harness.TUNING_SEED + episodes - 1],
        "plain_controller": f"{law}_plain",
        "plain_gains": asdict(plain),
        "plain_tuning_reward": plain_score,
        "tuning_s": round(time.perf_counter() - started, 1),
    }


if __name__ == "__main__":
    raise SystemExit(main())
