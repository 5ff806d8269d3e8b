"""How far each id's committed numbers move when a policy's actions move by one ulp.

    python -m train.tolerance --out train/results/tolerance.json [--env ID ...]

A number that passes through arithmetic whose last bits depend on the CPU (torch's CPU
kernels, which the ``ppo_lstm`` runs are still evaluated by) is reproduced on another
machine only within the distance one rounding difference can carry it over an episode's
hundreds of control steps. This measures that distance instead of guessing it: each policy
plays the id's held-out set with every action of every step nudged by one ulp (float32,
``np.nextafter``) up, then down, and the change of its mean main metric (and the largest
change of one episode's) is recorded against the unperturbed run. The policies measured
are each id's best learned and best classical policy and every policy still evaluated by
torch (:data:`waveglider.policy.NETWORKS`); the last are what the reproduction checks
compare within (``tests/test_reproducible.py``), at twice the larger of the two shifts.

The policies evaluated in the core's fixed order (every controller and every PPO/SAC
network) are reproduced bitwise and need no tolerance; their shifts here show how large a
difference the fixed order saves.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from train import harness
from train.harness import Policy, run_held_out
from waveglider import controllers
from waveglider.policy import read_run, run_network

RESULTS = Path(__file__).parent / "results"
"""The committed models and summary."""

TOLERANCE_FACTOR = 2.0
"""The reproduction checks allow twice the larger measured one-ulp shift (a change of CPU
perturbs differently from a uniform nudge; both are one rounding per action)."""


def nudged(policy: Policy, direction: float) -> Policy:
    """``policy`` with every action moved by one float32 ulp toward ``direction`` (±∞)."""

    def play(obs: np.ndarray) -> np.ndarray:
        a = np.asarray(policy(obs), dtype=np.float32)
        return np.nextafter(a, np.float32(direction))

    return play


def policy_of(env_id: str, name: str, summary: dict[str, Any], models: Path) -> tuple:
    """(a fresh policy factory, the env kwargs, "fixed" or "torch") of a policy of the
    committed summary: a saved run or a controller with the gains the summary records."""
    if (models / name / "model.zip").exists() or (models / name / "student.json").exists():
        run = read_run(models / name)
        path = "fixed" if run_network(run) is not None else "torch"
        return (lambda: harness.load_policy(models / name)), run.env_kwargs, path
    entry = summary["envs"][env_id]["policies"][name]
    if "limit_deg" in entry and "gains" not in entry:
        # The transit ids' best fixed stop (no thrust), where it is the best classical.
        limit = float(entry["limit_deg"])
        return (lambda: controllers.fixed_policy(env_id, limit)), {}, "fixed"
    gains = entry.get("gains") or summary.get("policies", {}).get(name, {}).get("gains")
    if gains is None:
        raise ValueError(f"{env_id} {name}: neither a saved run nor recorded gains")
    return (
        lambda: controllers.classical_policy(env_id, gains),
        dict(entry.get("env_kwargs") or {}),
        "fixed",
    )


def measured(summary: dict[str, Any], env_id: str, models: Path = RESULTS) -> list[str]:
    """The policies of ``env_id`` to measure: its best learned and best classical, and every
    saved run still evaluated by torch."""
    entry = summary["envs"][env_id]
    names = [entry["best_learned"], entry["best_classical"]]
    for name, p in entry["policies"].items():
        if p.get("learned") and name not in names:
            run = read_run(models / name)
            if run_network(run) is None:
                names.append(name)
    return names


def shifts(env_id: str, make: Any, env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """The mean metric and its shifts under a one-ulp nudge up and down."""
    base = run_held_out(make(), env_id, **env_kwargs)
    metric = float(np.mean([e.metric for e in base]))
    out: dict[str, Any] = {"metric": metric}
    worst_episode = 0.0
    for label, direction in (("up", np.inf), ("down", -np.inf)):
        eps = run_held_out(nudged(make(), direction), env_id, **env_kwargs)
        out[f"shift_{label}"] = float(np.mean([e.metric for e in eps])) - metric
        worst_episode = max(
            worst_episode, max(abs(a.metric - b.metric) for a, b in zip(eps, base, strict=True))
        )
    out["max_shift"] = max(abs(out["shift_up"]), abs(out["shift_down"]))
    out["max_episode_shift"] = worst_episode
    out["relative"] = out["max_shift"] / abs(metric) if metric else None
    out["tolerance"] = TOLERANCE_FACTOR * out["max_shift"]
    return out


def measure(env_id: str, summary: dict[str, Any], models: Path = RESULTS) -> dict[str, Any]:
    """``env_id``'s entry of ``tolerance.json``: per measured policy its evaluation path and
    :func:`shifts`."""
    out = {}
    for name in measured(summary, env_id, models):
        make, kwargs, path = policy_of(env_id, name, summary, models)
        out[name] = {"path": path, **shifts(env_id, make, kwargs)}
        r = out[name]
        print(
            f"  {env_id} {name} ({path}): {r['metric']:.6g}, one ulp moves it by "
            f"{r['shift_up']:+.3g} / {r['shift_down']:+.3g} (relative {r['relative'] or 0:.2g})",
            flush=True,
        )
    return out


def main(argv: list[str] | None = None) -> dict[str, Any]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="the JSON file to write (its other ids kept)")
    p.add_argument("--env", action="append", help="only this id (repeatable; default: all)")
    args = p.parse_args(argv)
    import torch

    torch.set_num_threads(1)  # as train.evaluate
    summary = json.loads((RESULTS / "summary.json").read_text())
    wanted = args.env or list(summary["envs"])
    result: dict[str, Any] = {
        "method": (
            "every action of every step nudged by one float32 ulp up, then down; the shift of "
            "the mean main metric over the held-out set (train/tolerance.py)"
        ),
        "factor": TOLERANCE_FACTOR,
        "envs": {},
    }
    out = Path(args.out)
    if out.exists():  # another run's ids are kept
        result["envs"] = {**json.loads(out.read_text())["envs"], **result["envs"]}
    for env_id in wanted:
        result["envs"][env_id] = measure(env_id, summary)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {out}")
    return result


if __name__ == "__main__":
    main()
