"""The project's main job: evaluate the committed models and the tuned classical controllers on
every id's held-out set, train a short budget on one id, print the tables.

    python -m train.main [--out DIR] [--train-env ID] [--timesteps N] [--long]

Default (about 10 minutes on a 2-core machine): ``train.evaluate --subset`` of the committed
``train/results`` on all thirteen ids into ``DIR`` (default ``train-out``: ``summary.json``,
the plots, and the tables as ``summary.md``) — the first ids on their whole held-out sets, the
fast ids and the tethered glider's on the first episodes of theirs (``train.evaluate.SUBSET``:
64 transit, 16 waypoint and 16 station episodes; ``python -m train.evaluate --out DIR`` plays
the whole sets, as the committed summary has them) — then PPO on ``WaveGliderWings-v2`` for 200 000 steps (its
hyperparameter entry, 64 envs) into ``DIR/<run>``, scored on the same held-out episodes beside
the committed models of that id (``DIR/short_run.json``, and a line of ``DIR/summary.md``),
and the planner that knows the sea (the ceiling, ``train.planner``) on the first
:data:`PLANNER_EPISODES` held-out episodes of each id it has (``DIR/planner.json``), checked
against the committed ceiling's values of the same episodes.
It prints what it is doing as it goes, a progress bar of each held-out run on a terminal
(``--no-progress``: none) and the tables, aligned, with the README's comparison lines.

``--long`` instead trains every committed model again from its ``run.json`` (id, env
arguments, algorithm, budget, seed, hyperparameters, frame stack, residual scale on the
committed controller gains or on the committed student it names, privileged critic,
learning-curve period; a run chosen among its checkpoints is chosen again) into ``DIR`` and
evaluates those on the whole held-out sets (about three hours on 2 cores). Training is
deterministic for a given seed and torch version (the ``train`` extra pins it), so ``--long``
reproduces the committed models. The committed ``train/results`` are never written unless
``--out train/results`` is given.
"""

from __future__ import annotations

import argparse
import json
import shutil
import time
from pathlib import Path

import yaml

from train import evaluate, harness, report
from train.config import TrainConfig
from train.evaluate import COMMITTED
from train.train import train

PLANNER_EPISODES = {"default": 8, "WaveGliderWaypoint-v1": 1, "WaveGliderStation-v1": 0}
"""Held-out episodes the main job plays the ceiling's planner on, per id; 0: none (a waypoint
episode is 4800 steps, about 30 s on 2 cores; a station planner's candidates are 80 steps
long, about 80 s an episode, more than the main job's budget has left)."""

SHORT_ENV = "WaveGliderWings-v2"
SHORT_TIMESTEPS = 200_000


def long_configs(out: str, progress: bool, results: Path = COMMITTED) -> list[TrainConfig]:
    """The configuration of every committed model, from its ``run.json``: a run chosen among
    its checkpoints (``selected``) is trained under the name it was selected from, with the
    checkpoints of its ``config.yaml``; a run on a base run names that base in ``out``."""
    configs = []
    for run_json in sorted(results.glob("*/run.json")):
        run = json.loads(run_json.read_text())
        legacy = run_json.parent.name in evaluate.LEARNED_RUNS  # trained before env ids
        recorded = run_json.parent / "config.yaml"
        checkpoints = TrainConfig.checkpoint_freq
        if "selected" in run and recorded.exists():
            checkpoints = int(yaml.safe_load(recorded.read_text()).get("checkpoint_freq", 0))
        base = run.get("residual_base_run")
        configs.append(
            TrainConfig(
                algo=run["algorithm"],
                env_id="" if legacy else run["env_id"],
                propeller=bool(run["env_kwargs"].get("propeller", False)) if legacy else False,
                env_kwargs={} if legacy else run["env_kwargs"],
                timesteps=int(run["timesteps"]),
                num_envs=int(run["num_envs"]),
                seed=int(run["seed"]),
                frame_stack=int(run.get("frame_stack", 1)),
                residual=float(run.get("residual", 0.0)),
                residual_base_gains=run.get("residual_base_gains"),
                residual_base_run=str(Path(out) / base) if base else "",
                privileged=bool(run.get("privileged", False)),
                curve_freq=int(run.get("curve_freq", 0)),
                checkpoint_freq=checkpoints,
                hyperparameters=run["hyperparameters"],
                env_threads=1 if not legacy else 2,
                out=out,
                name=run["selected"]["from"] if "selected" in run else run_json.parent.name,
                progress=progress,
            )
        )
    return configs


def train_long(config: TrainConfig, results: Path = COMMITTED) -> None:
    """Trains one of :func:`long_configs`: a base run it needs is the committed one, copied
    into ``out`` (the distilled students are not trained again here); a committed run chosen
    among checkpoints is chosen again (``train.selection``) into its committed name."""
    from train import selection

    if config.residual_base_run:
        base = Path(config.residual_base_run)
        if not base.exists():
            shutil.copytree(results / base.name, base)
    run_dir = train(config)
    for run_json in results.glob("*/run.json"):
        run = json.loads(run_json.read_text())
        if run.get("selected", {}).get("from") == config.run_name:
            episodes = run["selected"]["validation_seeds"][1] - selection.VALIDATION_SEED + 1
            selection.select(run_dir, Path(config.out) / run_json.parent.name, episodes)


def short_run(args: argparse.Namespace) -> dict:
    """Trains the short budget and scores it beside the committed model of its id."""
    from train.config import zoo_entry

    config = TrainConfig(
        env_id=args.train_env,
        num_envs=int(zoo_entry("ppo", args.train_env).get("n_envs", 16)),
        timesteps=args.timesteps,
        eval_freq=0,
        checkpoint_freq=0,
        seed=args.seed,
        out=args.out,
        progress=args.progress,
    )
    print(f"training {config.run_name} on {args.train_env}: {args.timesteps:,} steps", flush=True)
    started = time.perf_counter()
    run_dir = train(config)
    took = time.perf_counter() - started
    # The episodes the main job's evaluation played (the subset of a fast id's set).
    stats = harness.run_held_out(
        harness.load_policy(run_dir),
        args.train_env,
        evaluate.SUBSET.get(args.train_env),
        **evaluate.run_env_kwargs(run_dir),
    )
    short = harness.summarize(stats)
    result = {
        "env_id": args.train_env,
        "run": config.run_name,
        "timesteps": args.timesteps,
        "training_s": round(took, 1),
        "metric": short["metric"],
        "ci95": short["ci95"],
    }
    (Path(args.out) / "short_run.json").write_text(json.dumps(result, indent=1) + "\n")
    return result


def report_short_run(out: str | Path, summary: dict, short: dict) -> Path:
    """Prints the short run beside the committed best of its id
    (:func:`train.report.short_run_line`) and writes ``out/summary.md`` with it."""
    env = summary["envs"].get(short["env_id"], {"policies": {}})
    print(report.short_run_line(short, env))
    path = report.write_markdown(out, summary, short)
    print(f"wrote {path}")
    return path


def planner_subset(
    out: str | Path, episodes: int | None = None, ids: tuple[str, ...] | None = None
) -> dict:
    """The ceiling's planner on the first held-out episodes of each id it has (``ids``:
    only these), ``episodes`` of each (default :data:`PLANNER_EPISODES`), into
    ``out/planner.json``, each beside the committed ceiling's values of the same episodes
    (equal on any machine: the planner's arithmetic is the core's)."""
    from train import planner

    committed = json.loads((COMMITTED / "planner.json").read_text())
    result = {}
    for env_id in ids or planner.PLANS:
        n = episodes or PLANNER_EPISODES.get(env_id, PLANNER_EPISODES["default"])
        if n == 0:
            continue
        entry = planner.measure(env_id, n)
        same = committed[env_id]["metric_per_episode"][:n]
        entry["committed_metric_per_episode"] = same
        entry["reproduces_committed"] = entry["metric_per_episode"] == same
        result[env_id] = entry
        verdict = "equal to" if entry["reproduces_committed"] else "DIFFERENT from"
        print(
            f"{env_id} {entry['name']} on {n} episodes: {entry['metric']:.4f} "
            f"({entry['control_steps_per_s']:.0f} control steps/s), {verdict} the committed "
            "ceiling's",
            flush=True,
        )
    (Path(out) / "planner.json").write_text(json.dumps(result, indent=1) + "\n")
    return result


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--long", action="store_true", help="train every committed model again")
    p.add_argument("--out", default="train-out", help="output folder")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--train-env", default=SHORT_ENV, choices=evaluate.TASK_IDS)
    p.add_argument("--timesteps", type=int, default=SHORT_TIMESTEPS)
    p.add_argument("--no-progress", dest="progress", action="store_false")
    args = p.parse_args(argv)
    Path(args.out).mkdir(parents=True, exist_ok=True)
    progress = [] if args.progress else ["--no-progress"]
    if args.long:
        for config in long_configs(args.out, args.progress):
            print(f"training {config.run_name}: {config.timesteps:,} steps", flush=True)
            train_long(config)
        evaluate.main(["--out", args.out, "--models", args.out, *progress])
        return
    summary = evaluate.main(["--out", args.out, "--subset", *progress])
    planner_subset(args.out)
    report_short_run(args.out, summary, short_run(args))


if __name__ == "__main__":
    main()
