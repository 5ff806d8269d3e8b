"""Picks a run's checkpoint on validation episodes, apart from the tuning and held-out ones.

    python -m train.selection --run DIR [--episodes 128] [--out DIR2]

A run trained with ``--checkpoint-freq N`` keeps its model every N steps
(``DIR/checkpoints/model_<steps>_steps.zip`` with its observation statistics). On a task as
noisy as station keeping the policy's return swings from one point of its learning curve to
the next (``curve.json``: −67 to −86 on the tuning episodes), so its last model is one draw of
many. This plays every checkpoint and the final model on the id's validation episodes
(seeds :data:`VALIDATION_SEED` …, used by nothing else: the tuning seeds are the laws' and
the curve's, the held-out seeds the summary's) and writes the one with the best mean return
as a run folder of its own (``DIR2``, default ``DIR_selected``: ``model.zip``,
``vecnormalize.pkl``, ``network.npz``, ``run.json`` with a ``selected`` record of every
candidate's validation score, and the run's ``config.yaml`` and ``curve.json``), which the
evaluation plays like any run. The held-out episodes are never played here.
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from train import harness

VALIDATION_SEED = harness.VALIDATION_SEED
"""First episode seed of the validation episodes (owned by :mod:`train.harness`)."""

VALIDATION_EPISODES = 128
"""Validation episodes per candidate (``--episodes``)."""

CHECKPOINT = re.compile(r"model_(\d+)_steps\.zip")


def candidates(run_dir: Path) -> list[tuple[int | None, Path, Path]]:
    """(env steps, model, observation statistics) of every checkpoint of ``run_dir`` in step
    order, then its final model (steps None)."""
    found = []
    for model in (run_dir / "checkpoints").glob("model_*_steps.zip"):
        match = CHECKPOINT.fullmatch(model.name)
        if match is None:
            continue
        steps = int(match.group(1))
        stats = model.with_name(f"model_vecnormalize_{steps}_steps.pkl")
        if not stats.exists():
            raise FileNotFoundError(f"checkpoint {model} has no observation statistics {stats}")
        found.append((steps, model, stats))
    found.sort(key=lambda c: c[0])
    found.append((None, run_dir / "model.zip", run_dir / "vecnormalize.pkl"))
    return found


def assemble(run_dir: Path, model: Path, stats: Path, out: Path) -> None:
    """A run folder at ``out`` of ``run_dir``'s record (its ``run.json``, ``config.yaml`` and
    the whole run's ``curve.json``) with ``model`` and ``stats``. A base run named beside
    ``run_dir`` is named by its absolute path where ``out`` is not beside it too."""
    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(model, out / "model.zip")
    shutil.copyfile(stats, out / "vecnormalize.pkl")
    for name in ("config.yaml", "curve.json"):
        if (run_dir / name).exists():
            shutil.copyfile(run_dir / name, out / name)
    run = json.loads((run_dir / "run.json").read_text())
    base = run.get("residual_base_run")
    if base and not Path(base).is_absolute() and out.resolve().parent != run_dir.resolve().parent:
        run["residual_base_run"] = str((run_dir.parent / base).resolve())
    (out / "run.json").write_text(json.dumps(run, indent=1) + "\n")
    (out / "network.npz").unlink(missing_ok=True)


def validation_return(directory: Path, episodes: int) -> float:
    """The saved run's mean return on the validation episodes of its id."""
    from train.evaluate import run_env_kwargs
    from waveglider.policy import load_policy, read_run

    env_id = read_run(directory).env_id
    played = harness.run(
        load_policy(directory),
        env_id,
        episodes,
        seed=VALIDATION_SEED,
        **run_env_kwargs(directory),
    )
    return float(np.mean([e.reward for e in played]))


def select(run_dir: Path, out: Path, episodes: int = VALIDATION_EPISODES) -> dict[str, Any]:
    """Plays every candidate of ``run_dir`` on ``episodes`` validation episodes and writes the
    best as a run folder at ``out``; returns its ``selected`` record."""
    from waveglider.policy import write_network

    if episodes < 2:
        raise ValueError(f"--episodes must be at least 2, got {episodes}")
    if not (run_dir / "run.json").exists():
        raise FileNotFoundError(f"--run: {run_dir} has no run.json (not a finished run)")
    if out.resolve() == run_dir.resolve():
        raise ValueError(f"--out must be another folder than --run, got {str(out)!r} for both")
    found = candidates(run_dir)
    if len(found) == 1:
        print(f"note: {run_dir} has no checkpoints; its final model is the only candidate")
    scores = []
    with tempfile.TemporaryDirectory() as scratch:
        for steps, model, stats in found:
            here = Path(scratch) / f"{steps}"
            assemble(run_dir, model, stats, here)
            score = validation_return(here, episodes)
            scores.append({"timesteps": steps, "validation_return": score})
            label = "final" if steps is None else f"{steps} steps"
            print(f"  {label}: {score:.4f}", flush=True)
    best = max(range(len(scores)), key=lambda i: scores[i]["validation_return"])
    steps, model, stats = found[best]
    assemble(run_dir, model, stats, out)
    record = {
        "from": run_dir.name,
        "timesteps": scores[best]["timesteps"],
        "validation_seeds": [VALIDATION_SEED, VALIDATION_SEED + episodes - 1],
        "candidates": scores,
    }
    run = json.loads((out / "run.json").read_text())
    run["selected"] = record
    (out / "run.json").write_text(json.dumps(run, indent=1) + "\n")
    write_network(out)
    return record


def main(argv: list[str] | None = None) -> dict[str, Any]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", required=True, help="a finished run trained with checkpoints")
    p.add_argument("--episodes", type=int, default=VALIDATION_EPISODES)
    p.add_argument("--out", help="the selected run's folder (default: RUN_selected)")
    args = p.parse_args(argv)
    import torch

    torch.set_num_threads(1)
    run_dir = Path(args.run)
    out = Path(args.out) if args.out else run_dir.with_name(run_dir.name + "_selected")
    record = select(run_dir, out, args.episodes)
    chosen = "the final model" if record["timesteps"] is None else f"{record['timesteps']} steps"
    print(f"selected {chosen} of {record['from']} into {out}")
    return record


if __name__ == "__main__":
    main()
