"""The ceiling of each fast id: the planner that knows the sea, on the id's held-out episodes.

    python -m train.planner --out train/results/planner.json [--env ID ...] [--episodes N]
    python -m train.planner --knows spectrum --out train/results/planner_spectrum.json

Plays :class:`waveglider.planning.Planner` — receding-horizon predictive sampling on copies of
each env's true state, the future sea included — on the first episodes of each id's held-out
set, with the options of :data:`PLANS`, and writes per id its main metric, 95 % interval, the
per-episode values and the planner's speed. ``train.evaluate`` puts it beside the id's
policies as ``planner (knows the sea)``: the ceiling, with the headroom over the best
classical law and the share of it the best learned policy takes (``train.report``). It is
not a policy a glider can run (it reads the future sea).

With ``--knows spectrum`` the same planner knows only what a glider could: its state and the
sea's spectrum, the phases imagined (``imagined`` seas per candidate, drawn anew every control
step). ``train.evaluate`` puts it beside the policies as ``planner (knows the spectrum)``: the
realistic row, on the first :data:`SPECTRUM_EPISODES` held-out episodes (it rolls out four
times as many lanes).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from train import harness
from train.committed import tuned_guidance
from waveglider import controllers
from waveglider.planning import Planner, stop_grid

RESULTS = Path(__file__).parent / "results"

NAME = "planner (knows the sea)"
"""The ceiling's name in the summary and the tables."""

SPECTRUM_NAME = "planner (knows the spectrum)"
"""The realistic planner's name: the sea's spectrum known, its phases not."""

IMAGINED = 4
"""Seas the realistic planner scores each candidate in."""

SPECTRUM_EPISODES = 32
"""Held-out episodes the realistic planner plays (the first of each id's set)."""


def plans(env_id: str) -> dict[str, Any]:
    """The planner of each fast id.

    - Transit (``WaveGliderWings-v2``, ``WaveGlider-v2``): predictive sampling over both stops
      at 10°, 15°, …, 60° held for 1 s (with the propeller, the thrust the tuned law commands).
    - Waypoints: the same stop grid and the tuned law itself as candidates, planned 1 s ahead
      in closed loop (the law steering and setting the thrust at every step of every
      candidate, as it would).
    - The tethered glider's transit (``WaveGliderTethered-v0``): as ``WaveGlider-v2``'s over
      10°, 15°, …, 40° (its largest stop is 40.1°).
    - Station: both stops offset from the tuned law's by −0.8, −0.6, …, +0.8 (action units)
      for 1 s, then the law alone for the rest of a 20 s horizon (the rollout algorithm: a
      shorter look sees the approach and not the overshoot, and at 1 s the plans score 2–5×
      worse than the law on the first 4 episodes).
    """
    limits = range(10, 61, 5)
    if env_id == "WaveGliderTethered-v0":
        # The tethered glider's transit as WaveGlider-v2's: both stops at 10°, 15°, …, 40°
        # (its largest is 40.1°) held for 1 s, the thrust the tuned law's.
        return {
            "parameterisation": "grid",
            "grid": stop_grid(env_id, range(10, 41, 5)),
            "horizon": 4,
            "base": True,
            "from_base": [2],
        }
    if env_id == "WaveGliderWings-v2":
        return {"parameterisation": "grid", "grid": stop_grid(env_id, limits), "horizon": 4}
    if env_id == "WaveGlider-v2":
        # The stops planned, the thrust the tuned law's (planning it over 0 or 2 N, the
        # planner never chose the thrust, and scored 4 % less on the first 16 episodes).
        grid = stop_grid(env_id, limits)
        return {
            "parameterisation": "grid",
            "grid": grid,
            "horizon": 4,
            "base": True,
            "from_base": [2],
        }
    if env_id == "WaveGliderWaypoint-v1":
        grid = stop_grid(env_id, limits)
        law = np.full((1, grid.shape[1]), np.nan, np.float32)
        return {
            "parameterisation": "grid",
            "grid": np.concatenate([grid, law]),
            "horizon": 4,
            "base": True,
            "from_base": [2, 3],
            "closed_loop": True,
        }
    offsets = np.linspace(-0.8, 0.8, 9, dtype=np.float32)
    grid = np.zeros((len(offsets), 4), np.float32)
    grid[:, 0] = grid[:, 1] = offsets
    return {
        "parameterisation": "grid",
        "grid": grid,
        "horizon": 80,
        "hold": 4,
        "base": True,
        "from_base": [2, 3],
        "closed_loop": True,
        "residual": True,
    }


PLANS = (
    "WaveGliderWings-v2",
    "WaveGlider-v2",
    "WaveGliderWaypoint-v1",
    "WaveGliderStation-v1",
    "WaveGliderTethered-v0",
)
"""The ids with a planner ceiling."""

EPISODES = {"WaveGliderWaypoint-v1": 16, "WaveGliderStation-v1": 32, "WaveGliderTethered-v0": 32}
"""Ids played on fewer than their full held-out set (the waypoint episodes are 4800 steps; the
station planner rolls each candidate 80 steps ahead)."""


def planner_for(
    env_id: str, seed: int = 0, knows: str = "sea"
) -> tuple[Planner, dict[str, Any], dict[str, Any]]:
    """(the planner, the env kwargs it acts in, its options as recorded)."""
    options = plans(env_id)
    if knows == "spectrum":
        options.update(knows="spectrum", imagined=IMAGINED)
    env_kwargs: dict[str, Any] = {}
    base = None
    if options.pop("base", False):
        tuned = tuned_guidance(RESULTS)[env_id]
        env_kwargs = dict(tuned.get("env_kwargs") or {})
        base = controllers.classical_policy(env_id, tuned["gains"])
        options["base_policy"] = tuned["controller"]
    recorded = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in options.items()}
    options.pop("base_policy", None)
    return Planner(env_id, base=base, seed=seed, **options), env_kwargs, recorded


def measure(env_id: str, episodes: int | None = None, knows: str = "sea") -> dict[str, Any]:
    """The planner's entry of ``planner.json`` (``planner_spectrum.json``) for ``env_id``."""
    default = SPECTRUM_EPISODES if knows == "spectrum" else EPISODES.get(env_id)
    n = episodes or default or harness.held_out(env_id).episodes
    planner, env_kwargs, options = planner_for(env_id, knows=knows)
    started = time.perf_counter()
    eps = harness.run_held_out(planner, env_id, n, **env_kwargs)
    seconds = time.perf_counter() - started
    planner.close()
    control_steps = sum(round(e.elapsed_s / harness_dt(env_id)) for e in eps)
    summary = harness.summarize(eps)
    return {
        "name": SPECTRUM_NAME if knows == "spectrum" else NAME,
        "options": options,
        "env_kwargs": env_kwargs,
        "held_out": harness.held_out(env_id).describe(n),
        "episodes": n,
        **{k: summary[k] for k in ("metric", "ci95", "energy_j", "reward", "metric_per_episode")},
        "seconds": round(seconds, 1),
        "control_steps_per_s": round(control_steps / seconds, 1),
        "rollouts": planner.rollouts,
    }


def harness_dt(env_id: str) -> float:
    return controllers.control_dt(env_id)


def main(argv: list[str] | None = None) -> dict[str, Any]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="the JSON file to write (merged into)")
    p.add_argument("--env", action="append", choices=PLANS, help="only this id (repeatable)")
    p.add_argument("--episodes", type=int, help="episodes per id (default: EPISODES / full)")
    p.add_argument(
        "--knows",
        choices=("sea", "spectrum"),
        default="sea",
        help="the true future sea (the ceiling) or its spectrum only (the realistic row)",
    )
    args = p.parse_args(argv)
    out = Path(args.out)
    result = json.loads(out.read_text()) if out.exists() else {}
    for env_id in args.env or PLANS:
        result[env_id] = measure(env_id, args.episodes, args.knows)
        r = result[env_id]
        print(
            f"{env_id} {r['name']}: {r['metric']:.4f} [{r['ci95'][0]:.4f}, {r['ci95'][1]:.4f}] on "
            f"{r['episodes']} episodes, {r['seconds']:.0f} s ({r['control_steps_per_s']:.0f} "
            "control steps/s)",
            flush=True,
        )
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {out}")
    return result


if __name__ == "__main__":
    main()
