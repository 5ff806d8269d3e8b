"""How far the fast physics is from RK4 at 1 ms: one command, one table.

    python -m train.fidelity [--episodes 64] [--steps 960] [--out DIR] [--quick]

The fast physics is what the fast ids (``WaveGlider-v2``, ``WaveGliderWings-v2``,
``WaveGliderWaypoint-v1``, ``WaveGliderStation-v1``) run by default: their vehicle preset's
integrator and sea summation at their physics step. The reference is the same vehicle on
RK4 at 1 ms with the direct sea sum (the ``stabilised`` preset; the ``default`` preset for
the paper's cases).

Two parts, written to ``DIR/fidelity.json`` and ``DIR/fidelity.md``:

- the paper's cases (``waveglider.cases``: the nominal run and the four sweeps, 30 s, mean v_x
  over the last 20 s) on both: each mean v_x must agree within 2 % or 0.003 m/s, and every
  trend the model reproduces must still hold (:data:`TRENDS`);
- per fast id, ``--episodes`` held-out episodes (the harness's seeds) under three policies —
  the tuned controller of the task (the committed gains of the first id of the task), a fixed
  setting (both stops at 30°, no thrust, the rudder centred or the autopilot on its course)
  and a seeded random policy — played on both physics with the same seeds and actions: the
  main metric's paired difference per episode, its mean relative to the reference mean (within
  2 %) and its 95 % interval (which should cover zero).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import waveglider
from train import harness
from waveglider import cases
from waveglider.controllers import classical_policy, fixed_policy

FAST_IDS = ("WaveGlider-v2", "WaveGliderWings-v2", "WaveGliderWaypoint-v1", "WaveGliderStation-v1")
"""The ids whose physics is measured."""

TUNED_GAINS_OF = {
    "WaveGlider-v2": "WaveGlider-v1",
    "WaveGliderWings-v2": "WaveGliderWings-v1",
    "WaveGliderWaypoint-v1": "WaveGliderWaypoint-v0",
    "WaveGliderStation-v1": "WaveGliderStation-v0",
}
"""Whose committed tuned gains (``train/results/guidance.json``) each fast id's controller uses."""

REFERENCE_DT = 0.001
"""The reference physics step (s): RK4 at 1 ms."""

REFERENCE_VEHICLE = "stabilised"
"""The fast ids' vehicle without the fast numerics: RK4 and the direct sea sum."""

REL_TOLERANCE = 0.02
ABS_TOLERANCE_M_S = 0.003
"""A paper case's mean v_x agrees within 2 % or 0.003 m/s."""

RESULTS = Path(__file__).resolve().parent / "results"


def _mean_vx(values: dict[str, float], keys: list[str]) -> list[float]:
    return [values[k] for k in keys]


TRENDS: dict[str, Callable[[dict[str, Any]], bool]] = {
    "nominal goes countercurrent": lambda s: s["nominal"]["mean_vx"] < 0.0,
    "20° and 30° stops countercurrent": lambda s: (
        s["joint_limit_deg"]["20"] < 0.0 and s["joint_limit_deg"]["30"] < 0.0
    ),
    "60° stops drift with the waves": lambda s: s["joint_limit_deg"]["60"] > 0.0,
    "45° much slower than 30°": lambda s: (
        s["joint_limit_deg"]["45"] > 0.5 * s["joint_limit_deg"]["30"]
    ),
    "wing area ×2 faster than ×1": lambda s: (
        s["wing_area_factor"]["2"] < s["wing_area_factor"]["1"]
    ),
    "wing area ×4 not slower than ×2": lambda s: (
        s["wing_area_factor"]["4"] <= s["wing_area_factor"]["2"] + 0.01
    ),
    "wing area ×4 gains less than ×2": lambda s: (
        s["wing_area_factor"]["2"] - s["wing_area_factor"]["4"]
        < s["wing_area_factor"]["1"] - s["wing_area_factor"]["2"]
    ),
    "wave frequency interior optimum": lambda s: _interior(
        _mean_vx(s["wave_frequency_rad_s"], ["1.5", "2.0", "2.5", "3.0"])
    ),
    "every wave frequency countercurrent": lambda s: all(
        v < 0.0 for v in s["wave_frequency_rad_s"].values()
    ),
    "wave amplitude interior optimum": lambda s: _interior(
        _mean_vx(s["wave_amplitude_m"], ["0.15", "0.20", "0.25", "0.30"])
    ),
}
"""The paper's trends this model reproduces, as the simulator's own case tests check them
(``crates/waveglider-sim/tests/paper_cases.rs``); v_x < 0 is against the waves."""


def _interior(v: list[float]) -> bool:
    best_middle = min(v[1], v[2])
    return v[0] > best_middle and v[3] > best_middle


FALLBACK_DT = 0.005
"""The step of a case whose own stability bound refuses the fast ids' step (s)."""


def paper_cases(
    config: dict[str, Any], dt: float, duration: float = 30.0, steps: dict | None = None
) -> dict[str, Any]:
    """mean v_x of the nominal run and every sweep value on ``config`` at ``dt`` (a run whose
    configuration refuses ``dt`` takes :data:`FALLBACK_DT`; ``steps`` records each run's)."""
    out: dict[str, Any] = {}
    for name in (cases.NOMINAL, *cases.SWEEPS):
        values = {}
        for key, run_config in cases.case_configs(name, config).items():
            try:
                sim = waveglider.Simulator(run_config, dt=dt)
                used = dt
            except waveglider.ConfigError:
                sim = waveglider.Simulator(run_config, dt=FALLBACK_DT)
                used = FALLBACK_DT
            if name == cases.NOMINAL:
                key = "mean_vx"
            if steps is not None:
                steps[f"{name}/{key}"] = used
            values[key] = cases.mean_vx(sim.run(duration, sample_every=0.01))
        out[name] = values
    return out


def compare_cases(reference: dict[str, Any], fast: dict[str, Any]) -> dict[str, Any]:
    """Per case value: both mean v_x, the difference and whether it is within tolerance; and
    every trend on both."""
    rows = []
    for case, values in reference.items():
        for key, ref in values.items():
            new = fast[case][key]
            diff = new - ref
            within = abs(diff) <= max(REL_TOLERANCE * abs(ref), ABS_TOLERANCE_M_S)
            rows.append(
                {
                    "case": case,
                    "value": key,
                    "reference_mean_vx": ref,
                    "fast_mean_vx": new,
                    "difference": diff,
                    "within": bool(within),
                }
            )
    trends = {
        name: {"reference": bool(check(reference)), "fast": bool(check(fast))}
        for name, check in TRENDS.items()
    }
    return {"rows": rows, "trends": trends}


def _random_policy(env_id: str, seed: int) -> Callable[[np.ndarray], np.ndarray]:
    """Uniform actions from a seeded stream: the same sequence on both physics (the harness
    calls it once per step with the whole batch)."""
    dim = len(waveglider.spec(env_id)["actions"])
    rng = np.random.default_rng(seed)

    def policy(obs: np.ndarray) -> np.ndarray:
        return rng.uniform(-1.0, 1.0, (obs.shape[0], dim)).astype(np.float32)

    return policy


def policies(env_id: str) -> dict[str, Callable[[], Callable[[np.ndarray], np.ndarray]]]:
    """The three policies of the task part, each a fresh policy per run."""
    guidance = json.loads((RESULTS / "guidance.json").read_text())
    gains = guidance[TUNED_GAINS_OF[env_id]]["gains"]
    return {
        "tuned": lambda: classical_policy(env_id, gains),
        "fixed 30°": lambda: fixed_policy(env_id, 30.0),
        "random": lambda: _random_policy(env_id, 0),
    }


def task_fidelity(env_id: str, episodes: int, steps: int | None) -> dict[str, Any]:
    """Per policy: the main metric on both physics, per episode, and its paired comparison."""
    kwargs: dict[str, Any] = {} if steps is None else {"max_episode_steps": steps}
    reference_kwargs = {"vehicle": REFERENCE_VEHICLE, "physics_dt": REFERENCE_DT, **kwargs}
    spec = waveglider.spec(env_id)
    seed = harness.held_out(env_id).seed
    out: dict[str, Any] = {
        "metric": spec["metric"],
        "fast_physics_dt_s": spec["physics_dt"],
        "fast_vehicle": spec["default_vehicle"],
        "episodes": episodes,
        "steps": steps or spec["max_episode_steps"],
        "policies": {},
    }
    for name, make in policies(env_id).items():
        timings = {}
        started = time.perf_counter()
        ref = harness.run(make(), env_id, episodes, seed=seed, **reference_kwargs)
        timings["reference_s"] = time.perf_counter() - started
        started = time.perf_counter()
        new = harness.run(make(), env_id, episodes, seed=seed, **kwargs)
        timings["fast_s"] = time.perf_counter() - started
        a, b = [e.metric for e in new], [e.metric for e in ref]
        pair = harness.paired(a, b, spec["lower_is_better"])
        out["policies"][name] = {
            "reference_metric": float(np.mean(b)),
            "fast_metric": float(np.mean(a)),
            "reference_per_episode": b,
            "fast_per_episode": a,
            "paired": pair,
            "within": bool(
                pair["relative_gain"] is not None and abs(pair["relative_gain"]) <= REL_TOLERANCE
            ),
            "interval_covers_zero": bool(pair["ci95"][0] <= 0.0 <= pair["ci95"][1]),
            **timings,
        }
    return out


def fast_case_config() -> tuple[dict[str, Any], float]:
    """The paper's cases on the fast numerics: the `default` preset with the fast ids'
    integrator and sea summation, at their physics step."""
    fast = waveglider.resolve_config(waveglider.spec(FAST_IDS[0])["default_vehicle"])
    numerics = {k: fast[k] for k in ("integrator",) if k in fast}
    if "summation" in fast.get("sea", {}):
        numerics["sea"] = {"summation": fast["sea"]["summation"]}
    return numerics, float(waveglider.spec(FAST_IDS[0])["physics_dt"])


def markdown(result: dict[str, Any]) -> str:
    """The tables of docs/performance.md."""
    lines = []
    c = result["cases"]
    meta = result["meta"]
    lines.append(
        f"Paper's cases: RK4 at {1e3 * REFERENCE_DT:g} ms against the fast numerics at "
        f"{1e3 * meta['fast_dt_s']:g} ms ({json.dumps(meta['fast_numerics'])}); mean v_x over "
        "the last 20 s of 30 s."
    )
    lines.append("")
    lines.append(
        "| case | value | RK4 1 ms (m/s) | fast (m/s) | fast step (ms) | difference "
        "| within 2 % or 0.003 |"
    )
    lines.append("|---|---|---|---|---|---|---|")
    for r in c["rows"]:
        step = 1e3 * r.get("fast_dt_s", meta["fast_dt_s"])
        lines.append(
            f"| {r['case']} | {r['value']} | {r['reference_mean_vx']:+.4f} | "
            f"{r['fast_mean_vx']:+.4f} | {step:g} | {r['difference']:+.4f} | "
            f"{'yes' if r['within'] else 'no'} |"
        )
    kept = sum(t["fast"] == t["reference"] for t in c["trends"].values())
    lines.append("")
    lines.append(
        f"Trends: {kept} of {len(c['trends'])} agree between the two "
        f"(held on RK4 1 ms: {sum(t['reference'] for t in c['trends'].values())}; on the fast "
        f"numerics: {sum(t['fast'] for t in c['trends'].values())})."
    )
    lines.append("")
    lines.append(
        "| id | policy | episodes × steps | metric, RK4 1 ms | metric, fast | paired mean "
        "difference [95 %] | relative | within 2 % | interval covers 0 |"
    )
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for env_id, t in result["tasks"].items():
        for name, p in t["policies"].items():
            pair = p["paired"]
            lo, hi = pair["ci95"]
            rel = pair["relative_gain"]
            lines.append(
                f"| `{env_id}` | {name} | {t['episodes']} × {t['steps']} | "
                f"{p['reference_metric']:.4g} | {p['fast_metric']:.4g} | "
                f"{pair['mean_difference']:+.3g} [{lo:+.3g}, {hi:+.3g}] | "
                f"{'n/a' if rel is None else f'{100 * rel:+.2f} %'} | "
                f"{'yes' if p['within'] else 'no'} | "
                f"{'yes' if p['interval_covers_zero'] else 'no'} |"
            )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=64, help="held-out episodes per id")
    parser.add_argument(
        "--steps",
        type=int,
        default=960,
        help="env steps per episode at most (240 s; the transit ids' episodes are shorter)",
    )
    parser.add_argument("--ids", nargs="+", default=list(FAST_IDS), choices=FAST_IDS)
    parser.add_argument("--no-cases", action="store_true", help="skip the paper's cases")
    parser.add_argument("--out", type=Path, default=Path("fidelity-out"))
    parser.add_argument(
        "--quick", action="store_true", help="4 episodes × 20 steps, 3 s cases (a smoke run)"
    )
    args = parser.parse_args(argv)
    episodes, steps, duration = args.episodes, args.steps, 30.0
    if args.quick:
        episodes, steps, duration = 4, 20, 3.0
    numerics, fast_dt = fast_case_config()
    result: dict[str, Any] = {
        "meta": {
            "reference_dt_s": REFERENCE_DT,
            "fast_dt_s": fast_dt,
            "fast_numerics": numerics,
            "waveglider": waveglider.__version__,
            "case_duration_s": duration,
        }
    }
    if not args.no_cases:
        reference = paper_cases({}, REFERENCE_DT, duration)
        used: dict[str, float] = {}
        fast = paper_cases(numerics, fast_dt, duration, used)
        result["cases"] = compare_cases(reference, fast)
        for row in result["cases"]["rows"]:
            row["fast_dt_s"] = used[f"{row['case']}/{row['value']}"]
    else:
        result["cases"] = {"rows": [], "trends": {}}
    result["tasks"] = {}
    for env_id in args.ids:
        limit = min(steps, int(waveglider.spec(env_id)["max_episode_steps"]))
        result["tasks"][env_id] = task_fidelity(env_id, episodes, limit)
        print(f"{env_id}: done", flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "fidelity.json").write_text(json.dumps(result, indent=1) + "\n")
    (args.out / "fidelity.md").write_text(markdown(result))
    print(markdown(result), end="")
    if any(math.isnan(r["difference"]) for r in result["cases"]["rows"]):
        raise SystemExit("a case gave NaN")
    return result


if __name__ == "__main__":
    main()
