"""Hyperparameter searches of an algorithm on one id, scored on the tuning seeds (never the
held-out ones), with Optuna as RL Zoo uses it: a seeded TPE sampler whose first trial is the
id's current entry, every trial's parameters and score kept.

    python -m train.search --env WaveGliderWings-v2 --algo ppo --trials 16 --timesteps 200000
        [--jobs 2] [--sampler tpe|random] [--seed 0] [--out search-out]

Each trial trains ``--timesteps`` steps with one env thread and one torch thread, then plays
its deterministic policy on the id's tuning episodes (``train.harness.TUNING_SEED`` …, as many
as the tuning of its classical controller uses, :data:`SCORE_EPISODES`) and is scored by the
mean episode return, the fast ids' main metric. ``--jobs`` trials run at once in worker
processes (Optuna's ask-and-tell interface: the sampler proposes a trial whenever a worker is
free, with what the finished ones scored, the running ones counted as bad by TPE's constant
liar). Each trial is reproducible from its recorded values (its training is seeded); with
``--jobs`` > 1 the sequence of proposals is not, since it depends on which trial finishes
first. The report is written after every trial; a failed trial is kept with its error.

On the fast ids (:data:`RUN_SPACE`) a trial also draws the run's own settings: the residual
scale on the id's tuned wave-aware controller (``train/results/guidance.json``) and the
steps of motion history the env appends to the observation. ``DIR/<algo>_<id>.json`` lists
every trial, best first; its winner goes into ``train/hyperparams/<algo>.yml`` (copied by
hand: a search result is a decision to review, not to apply blindly).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

import numpy as np

FAST_IDS = ("WaveGliderWings-v2", "WaveGlider-v2", "WaveGliderWaypoint-v1", "WaveGliderStation-v1")
"""The ids whose trials also draw the run's settings (:data:`RUN_SPACE`)."""

NUM_ENVS = 64
"""Envs per trial on the fast ids (as their hyperparameter entries train)."""

SCORE_EPISODES = {
    "WaveGliderWings-v2": 64,
    "WaveGlider-v2": 64,
    "WaveGliderWaypoint-v1": 32,
    "WaveGliderStation-v1": 32,
}
"""Tuning episodes a trial is scored on (16 for an id not named)."""

PPO_SPACE: dict[str, tuple[str, Any]] = {
    # name: ("log", (low, high)) | ("choice", [values])
    "learning_rate": ("log", (5e-5, 2e-3)),
    "n_steps": ("choice", [64, 128, 256]),
    "batch_size": ("choice", [1024, 2048, 4096]),
    "n_epochs": ("choice", [3, 5, 10]),
    "gamma": ("choice", [0.98, 0.99, 0.995, 0.999]),
    "gae_lambda": ("choice", [0.9, 0.95, 0.98]),
    "clip_range": ("choice", [0.1, 0.2, 0.3]),
    "ent_coef": ("choice", [0.0, 1e-4, 1e-3, 1e-2]),
    "log_std_init": ("choice", [-1.5, -1.0, -0.5, 0.0]),
    "net_arch": ("choice", ["64x64", "128x128", "256x256"]),
}
"""PPO's space (the first ids' searches drew from a coarser one; their results say so)."""

SPACES: dict[str, dict[str, tuple[str, Any]]] = {
    "ppo": PPO_SPACE,
    "ppo_lstm": {**PPO_SPACE, "lstm_hidden_size": ("choice", [32, 64, 128])},
    "sac": {
        "learning_rate": ("log", (1e-4, 1e-3)),
        "batch_size": ("choice", [128, 256]),
        "gamma": ("choice", [0.98, 0.99, 0.995]),
        "tau": ("choice", [0.005, 0.02]),
        "train_freq": ("choice", [1, 4]),
        "net_arch": ("choice", ["64x64", "256x256"]),
    },
}
"""The algorithms' hyperparameters a trial draws."""

POLICY_KEYS = ("net_arch", "log_std_init", "lstm_hidden_size")
"""Drawn names that are ``policy_kwargs`` entries rather than the algorithm's arguments."""

RUN_SPACE: dict[str, tuple[str, Any]] = {
    "residual": ("choice", [0.0, 0.1, 0.25, 0.5]),
    "motion_history": ("choice", [1, 2, 4, 8]),
}
"""The fast ids' run settings a trial draws (residual 0: learning from scratch)."""

ENTRY_RUN = {"residual": 0.25, "motion_history": 4}
"""The run settings of the first trial (with the id's entry): residual PPO at a quarter scale,
the entry's motion history."""


def suggest(trial: Any, space: dict[str, tuple[str, Any]]) -> dict[str, Any]:
    """The trial's values of ``space`` (Optuna's suggest_* calls)."""
    values = {}
    for name, (kind, domain) in space.items():
        if kind == "log":
            values[name] = trial.suggest_float(name, *domain, log=True)
        else:
            values[name] = trial.suggest_categorical(name, domain)
    return values


def split(values: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """Drawn values → (the algorithm's keyword arguments, the run's settings)."""
    run = {k: values[k] for k in RUN_SPACE if k in values}
    hyper: dict[str, Any] = {}
    policy: dict[str, Any] = {}
    for k, v in values.items():
        if k in run:
            continue
        if k == "net_arch":
            policy[k] = [int(x) for x in str(v).split("x")]
        elif k in POLICY_KEYS:
            policy[k] = v
        else:
            hyper[k] = v
    if policy:
        hyper["policy_kwargs"] = policy
    return hyper, run


def entry_values(algo: str, env_id: str) -> dict[str, Any]:
    """The id's current entry of ``train/hyperparams/<algo>.yml`` as drawn values (the first
    trial, enqueued): the entries of the space the file sets."""
    from train.config import zoo_entry

    entry = zoo_entry(algo, env_id)
    policy = entry.get("policy_kwargs", {})
    out: dict[str, Any] = {}
    for name in SPACES[algo]:
        if name == "net_arch" and "net_arch" in policy:
            out[name] = "x".join(str(n) for n in policy["net_arch"])
        elif name in policy:
            out[name] = policy[name]
        elif name in entry:
            out[name] = entry[name]
    out.setdefault("log_std_init", 0.0)  # SB3's default
    if env_id in FAST_IDS:
        history = entry.get("env_kwargs", {}).get("motion_history", ENTRY_RUN["motion_history"])
        out.update({**ENTRY_RUN, "motion_history": history})
    return {k: v for k, v in out.items() if k in SPACES[algo] or k in RUN_SPACE}


def trial(args: tuple[str, str, int, int, dict[str, Any], dict[str, Any], str, int]) -> dict:
    """Trains one trial and scores it (run in a worker process)."""
    from train import harness
    from train.config import TrainConfig
    from train.train import train

    env_id, algo, timesteps, seed, hyper, run, out, index = args
    from train.evaluate import run_env_kwargs

    env_kwargs = {"motion_history": run["motion_history"]} if run.get("motion_history") else {}
    config = TrainConfig(
        env_id=env_id,
        env_kwargs=env_kwargs,
        algo=algo,
        residual=float(run.get("residual", 0.0)),
        timesteps=timesteps,
        seed=seed,
        num_envs=NUM_ENVS if env_id in FAST_IDS else 16,
        env_threads=1,
        eval_freq=0,
        checkpoint_freq=0,
        out=out,
        name=f"trial_{index:02d}",
        progress=False,
        hyperparameters=hyper,
    )
    started = time.perf_counter()
    run_dir = train(config)
    episodes = SCORE_EPISODES.get(env_id, 16)
    stats = harness.run(
        harness.load_policy(run_dir),
        env_id,
        episodes,
        seed=harness.TUNING_SEED,
        num_threads=1,
        **run_env_kwargs(run_dir),  # the env the trial trained on
    )
    return {
        "trial": index,
        "hyperparameters": hyper,
        "run": run,
        "tuning_reward": float(np.mean([e.reward for e in stats])),
        "tuning_metric": harness.summarize(stats)["metric"],
        "seconds": round(time.perf_counter() - started, 1),
    }


def sampler(kind: str, seed: int) -> Any:
    """Optuna's sampler: TPE (RL Zoo's choice) with 5 random start-up trials, or random."""
    import optuna

    if kind == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    # constant_liar: a trial asked while others run counts them as bad, so parallel asks
    # do not propose the same point.
    return optuna.samplers.TPESampler(
        n_startup_trials=5, seed=seed, multivariate=True, constant_liar=True
    )


def search(
    env_id: str,
    algo: str,
    trials: int,
    timesteps: int,
    jobs: int,
    out: Path,
    seed: int = 0,
    sampler_kind: str = "tpe",
) -> dict[str, Any]:
    """Runs the search and returns its report (also written to ``out``)."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(direction="maximize", sampler=sampler(sampler_kind, seed))
    study.enqueue_trial(entry_values(algo, env_id))
    space = dict(SPACES[algo])
    if env_id in FAST_IDS:
        space.update(RUN_SPACE)
    work = out / f"{algo}_{env_id}"
    results: list[dict[str, Any]] = []
    pending: dict[Any, Any] = {}
    started = time.perf_counter()
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        asked = 0
        while len(results) < trials:
            while asked < trials and len(pending) < jobs:
                t = study.ask()
                hyper, run = split(suggest(t, space))
                job = (env_id, algo, timesteps, seed, hyper, run, str(work), t.number)
                pending[pool.submit(trial, job)] = t
                asked += 1
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                t = pending.pop(future)
                try:
                    r = future.result()
                except Exception as error:  # noqa: BLE001 (a failed trial is told, kept, reported)
                    study.tell(t, state=optuna.trial.TrialState.FAIL)
                    hyper, run = split(t.params)
                    r = {"trial": t.number, "hyperparameters": hyper, "run": run}
                    r.update({"failed": repr(error), "tuning_reward": None})
                    print(f"trial {t.number} failed: {error!r}", flush=True)
                else:
                    study.tell(t, r["tuning_reward"])
                    print(
                        f"trial {r['trial']}: return {r['tuning_reward']:.3f} "
                        f"({r['seconds']:.0f} s) {r['run']} {r['hyperparameters']}",
                        flush=True,
                    )
                r["params"] = t.params
                results.append(r)
                write_report(env_id, algo, timesteps, seed, sampler_kind, started, results, out)
    return write_report(env_id, algo, timesteps, seed, sampler_kind, started, results, out)


def write_report(
    env_id: str,
    algo: str,
    timesteps: int,
    seed: int,
    sampler_kind: str,
    started: float,
    results: list[dict[str, Any]],
    out: Path,
) -> dict[str, Any]:
    """The search's report, best first, written after every trial (a search cut short keeps
    what it found)."""
    score = lambda r: -math.inf if r["tuning_reward"] is None else r["tuning_reward"]
    results = sorted(results, key=score, reverse=True)
    report = {
        "env_id": env_id,
        "algorithm": algo,
        "sampler": (
            f"optuna {sampler_kind} (seed {seed}, constant liar); trial 0 is the id's entry"
        ),
        "timesteps_per_trial": timesteps,
        "num_envs": NUM_ENVS if env_id in FAST_IDS else 16,
        "seed": seed,
        "score": (
            f"mean episode return of {SCORE_EPISODES.get(env_id, 16)} tuning episodes "
            f"(seeds from 400 000)"
        ),
        "seconds": round(time.perf_counter() - started, 1),
        "trials": results,
    }
    out.mkdir(parents=True, exist_ok=True)
    (out / f"{algo}_{env_id}.json").write_text(json.dumps(report, indent=1) + "\n")
    return report


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--env", required=True)
    p.add_argument("--algo", choices=sorted(SPACES), default="ppo")
    p.add_argument("--trials", type=int, default=16)
    p.add_argument("--timesteps", type=int, default=200_000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--sampler", choices=["tpe", "random"], default="tpe")
    p.add_argument("--out", type=Path, default=Path("search-out"))
    args = p.parse_args(argv)
    if args.trials < 1 or args.timesteps < 1 or args.jobs < 1:
        p.error(
            f"--trials, --timesteps and --jobs must be positive, got {args.trials}, "
            f"{args.timesteps}, {args.jobs}"
        )
    report = search(
        args.env,
        args.algo,
        args.trials,
        args.timesteps,
        args.jobs,
        args.out,
        args.seed,
        args.sampler,
    )
    best = report["trials"][0]
    print(f"best: trial {best['trial']} {best['run']} {best['hyperparameters']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
