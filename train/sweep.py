"""Ray Tune sweeps: RL hyperparameters with early stopping, or design studies of the glider.

    python -m train.sweep --kind design [--wing-area 1,2,4] [--joint-limit 20,30,45]
        [--amplitude 0.2,0.3] [--frequency 2.0,2.5] [--duration 30] [--window 20]
        [--backend tune|tasks | --serial] [--out DIR] [--address ADDR]
    python -m train.sweep --kind rl --env WaveGliderWings-v0 [--lr 1e-4,3e-4,1e-3]
        [--entropy-coeff 0,0.01] [--random N] [--timesteps 100000] [--out DIR]

``--kind design`` runs one ``waveglider.Simulator`` per point of the grid wing area factor
(``wing.area_factor``) × joint limit (``joint.limit_deg``) × wave amplitude
(``sea.amplitude_m``) × wave frequency (``sea.frequency_rad_s``; the wavenumber stays at the
config's, as in the paper's case studies, unless ``--dispersion`` sets k = ω²/g) from the
paper's initial state, as Tune trials (default), plain Ray tasks (``--backend tasks``) or
in this process (``--serial``). Each point reports the mean forward speed over the last
``--window`` seconds (``mean_vx_m_s``, from the displacement as in ``waveglider cases``;
negative is countercurrent, i.e. progress into the waves), the net distance and the mean
|lift| of each wing. The simulation is deterministic, so every backend gives bitwise the same
numbers. Written to ``DIR`` (default ``sweep-out``): ``design.csv`` (one row per point, in
grid order; floats written with ``repr``, so they read back exactly), ``design.png``
(mean v_x against wing area, a line per joint limit, a panel per sea) and ``design.json``
(grid, settings, package versions).

``--kind rl`` runs PPO trials of :mod:`train.rllib` (the Rust batch on every EnvRunner) over
a grid of learning rate × entropy coefficient (or ``--random N`` samples from their ranges),
stopped at ``--timesteps`` env steps, with ASHA stopping the trials that trail on
``env_runners/episode_return_mean``. Every trial uses the same seed, so the trials meet the
same seas. Written to ``DIR``: ``rl.csv`` (one row per trial, best first) and Tune's
experiment folder ``tune/``. Each trial reserves one CPU for its learner plus one per env
runner (``--num-env-runners``, default 0: the learner's process samples), so a 2-CPU machine
runs two trials at a time.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

DESIGN_AXES: dict[str, tuple[str, str]] = {
    "wing_area_factor": ("wing", "area_factor"),
    "joint_limit_deg": ("joint", "limit_deg"),
    "amplitude_m": ("sea", "amplitude_m"),
    "frequency_rad_s": ("sea", "frequency_rad_s"),
}
"""Grid axis → its (section, field) in the vehicle config."""

DESIGN_METRICS = ("mean_vx_m_s", "distance_m", "mean_abs_lift1_n", "mean_abs_lift2_n")

DESIGN_COLUMNS = ("index", *DESIGN_AXES, "wavenumber_rad_m", *DESIGN_METRICS, "status")

RL_METRIC = "env_runners/episode_return_mean"


# --- design studies -----------------------------------------------------------------------------


def design_grid(
    wing_area: list[float],
    joint_limit: list[float],
    amplitude: list[float],
    frequency: list[float],
) -> list[dict[str, Any]]:
    """The grid's points, in row-major order (frequency fastest), each with its index."""
    values = (wing_area, joint_limit, amplitude, frequency)
    return [
        {"index": i, **dict(zip(DESIGN_AXES, combo, strict=True))}
        for i, combo in enumerate(itertools.product(*values))
    ]


def point_config(point: dict[str, Any], dispersion: bool = False) -> dict[str, Any]:
    """The vehicle config overrides of one grid point."""
    config: dict[str, dict[str, float]] = {}
    for axis, (section, field) in DESIGN_AXES.items():
        config.setdefault(section, {})[field] = float(point[axis])
    if dispersion:
        import waveglider

        gravity = waveglider.resolve_config()["sea"]["gravity_m_s2"]
        omega = float(point["frequency_rad_s"])
        config["sea"]["wavenumber_rad_m"] = omega * omega / gravity
    return config


def run_point(
    point: dict[str, Any],
    duration: float = 30.0,
    window: float = 20.0,
    dt: float | None = None,
    dispersion: bool = False,
) -> dict[str, Any]:
    """Simulates one grid point; returns the point with its metrics and ``status``
    (``"ok"``, or ``"diverged"`` with NaN metrics)."""
    import waveglider
    from waveglider.cases import distance_m, mean_abs_lift, mean_vx

    config = point_config(point, dispersion)
    sim = waveglider.Simulator(config, dt=waveglider.DEFAULT_DT if dt is None else dt)
    row = {**point, "wavenumber_rad_m": float(sim.config["sea"]["wavenumber_rad_m"])}
    try:
        log = sim.run(duration)
    except waveglider.DivergedError:
        return {**row, **dict.fromkeys(DESIGN_METRICS, math.nan), "status": "diverged"}
    lift1, lift2 = mean_abs_lift(log, window)
    return {
        **row,
        "mean_vx_m_s": mean_vx(log, window),
        "distance_m": distance_m(log),
        "mean_abs_lift1_n": lift1,
        "mean_abs_lift2_n": lift2,
        "status": "ok",
    }


def _design_trial(config: dict[str, Any]) -> None:
    """Tune function trainable: one grid point, one report."""
    from ray import tune

    tune.report(run_point(config["point"], **config["settings"]))


def run_design(
    points: list[dict[str, Any]],
    settings: dict[str, Any],
    backend: str = "tune",
    storage: Path | None = None,
) -> list[dict[str, Any]]:
    """Every point's row, in grid order, from ``backend``: ``serial`` (this process),
    ``tasks`` (one Ray task per point) or ``tune`` (one Tune trial per point)."""
    import waveglider

    for point in points:  # a bad config fails here, before anything is launched
        waveglider.Simulator(point_config(point, settings.get("dispersion", False)))
    if backend == "serial":
        rows = [run_point(p, **settings) for p in points]
    elif backend == "tasks":
        import ray

        remote = ray.remote(num_cpus=1)(run_point)
        rows = ray.get([remote.remote(p, **settings) for p in points])
    elif backend == "tune":
        from ray import tune

        tuner = tune.Tuner(
            tune.with_resources(_design_trial, {"cpu": 1}),
            param_space={"point": tune.grid_search(points), "settings": settings},
            run_config=tune.RunConfig(
                name="design",
                storage_path=str((storage or Path("sweep-out") / "tune").resolve()),
                verbose=0,
            ),
        )
        grid = tuner.fit()
        if grid.errors:
            raise RuntimeError(f"{len(grid.errors)} design trials failed: {grid.errors[0]}")
        rows = [{c: r.metrics[c] for c in DESIGN_COLUMNS} for r in grid]
    else:
        raise ValueError(f"backend must be serial, tasks or tune, got {backend!r}")
    rows = [{c: row[c] for c in DESIGN_COLUMNS} for row in rows]
    return sorted(rows, key=lambda row: row["index"])


def write_csv(rows: list[dict[str, Any]], path: Path) -> None:
    """Writes ``rows``; floats as ``repr`` (shortest round-trip form), so they read back
    bitwise."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})


def read_design_csv(path: Path) -> list[dict[str, Any]]:
    """``design.csv`` back as rows (the index an int, the status a string, the rest floats)."""
    with open(path, encoding="utf-8") as f:
        return [
            {
                k: int(v) if k == "index" else v if k == "status" else float(v)
                for k, v in row.items()
            }
            for row in csv.DictReader(f)
        ]


def design_figure(rows: list[dict[str, Any]], path: Path) -> None:
    """Mean v_x against wing area factor, one line per joint limit, one panel per sea."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    amplitudes = sorted({r["amplitude_m"] for r in rows})
    frequencies = sorted({r["frequency_rad_s"] for r in rows})
    limits = sorted({r["joint_limit_deg"] for r in rows})
    fig, axes = plt.subplots(
        len(amplitudes),
        len(frequencies),
        figsize=(3.2 * len(frequencies) + 1, 2.6 * len(amplitudes) + 0.6),
        sharex=True,
        sharey=True,
        squeeze=False,
    )
    for (i, a), (j, w) in itertools.product(enumerate(amplitudes), enumerate(frequencies)):
        ax = axes[i][j]
        for limit in limits:
            sel = sorted(
                (r["wing_area_factor"], r["mean_vx_m_s"])
                for r in rows
                if (r["amplitude_m"], r["frequency_rad_s"], r["joint_limit_deg"]) == (a, w, limit)
            )
            ax.plot(*zip(*sel, strict=True), "o-", label=f"L = {limit:g}°")
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_title(f"A = {a:g} m, ω = {w:g} rad/s", fontsize=9)
        if i == len(amplitudes) - 1:
            ax.set_xlabel("wing area factor (× S)")
        if j == 0:
            ax.set_ylabel("mean $v_x$ (m/s)")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Design study: mean forward velocity (negative: into the waves)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def design_main(args: argparse.Namespace) -> list[dict[str, Any]]:
    import waveglider

    points = design_grid(args.wing_area, args.joint_limit, args.amplitude, args.frequency)
    settings = {
        "duration": args.duration,
        "window": args.window,
        "dt": args.dt,
        "dispersion": args.dispersion,
    }
    out = Path(args.out)
    backend = "serial" if args.serial else args.backend
    if backend != "serial":
        from train.rllib import init_ray

        init_ray(args.address, args.num_cpus)
    rows = run_design(points, settings, backend, storage=out / "tune")
    write_csv(rows, out / "design.csv")
    design_figure(rows, out / "design.png")
    meta = {
        "grid": {
            "wing_area_factor": args.wing_area,
            "joint_limit_deg": args.joint_limit,
            "amplitude_m": args.amplitude,
            "frequency_rad_s": args.frequency,
        },
        "settings": {**settings, "dt": waveglider.DEFAULT_DT if args.dt is None else args.dt},
        "backend": backend,
        "points": len(rows),
        "waveglider_version": waveglider.__version__,
    }
    (out / "design.json").write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
    best = min((r for r in rows if r["status"] == "ok"), key=lambda r: r["mean_vx_m_s"])
    print(f"{len(rows)} points ({backend}) → {out / 'design.csv'}, {out / 'design.png'}")
    print("fastest into the waves: " + ", ".join(f"{k} = {best[k]:g}" for k in DESIGN_AXES))
    print(f"  mean v_x = {best['mean_vx_m_s']:+.4f} m/s")
    return rows


# --- RL hyperparameters -------------------------------------------------------------------------


def rl_param_space(args: argparse.Namespace) -> Any:
    """The PPO config of :mod:`train.rllib` with Tune search spaces for lr and entropy."""
    from ray import tune

    from train.rllib import build_config

    if args.random:
        lr = tune.loguniform(min(args.lr), max(args.lr)) if len(args.lr) > 1 else args.lr[0]
        ent = args.entropy_coeff
        entropy = tune.uniform(min(ent), max(ent)) if len(ent) > 1 else ent[0]
    else:
        lr, entropy = tune.grid_search(args.lr), tune.grid_search(args.entropy_coeff)
    config = build_config(
        args.env,
        args.env_kwargs,
        num_env_runners=args.num_env_runners,
        num_envs_per_runner=args.num_envs_per_runner,
        env_threads=args.env_threads,
        seed=args.seed,
        hyperparameters=args.hyperparameters,
    )
    return config.training(lr=lr, entropy_coeff=entropy)


def rl_rows(grid: Any, max_iterations: int, timesteps: int) -> list[dict[str, Any]]:
    """One row per trial: its lr, entropy coefficient, iterations, env steps, last and best
    mean episode return, whether ASHA stopped it early; best first."""
    rows = []
    for result in grid:
        df = result.metrics_dataframe
        history = (
            df[RL_METRIC].to_numpy(dtype=float)
            if df is not None and RL_METRIC in df
            else np.array([])
        )
        metrics = result.metrics or {}
        rows.append(
            {
                "trial": str(metrics.get("trial_id", result.path)),
                "lr": float(result.config["lr"]),
                "entropy_coeff": float(result.config["entropy_coeff"]),
                "iterations": int(metrics.get("training_iteration", 0)),
                "env_steps": int(metrics.get("num_env_steps_sampled_lifetime", 0)),
                "episode_return_mean": float(history[-1]) if len(history) else math.nan,
                "best_episode_return_mean": float(np.nanmax(history))
                if np.isfinite(history).any()
                else math.nan,
                "stopped_early": result.error is None
                and int(metrics.get("training_iteration", 0)) < max_iterations
                and int(metrics.get("num_env_steps_sampled_lifetime", 0)) < timesteps,
                "error": "" if result.error is None else type(result.error).__name__,
            }
        )

    def rank(row: dict[str, Any]) -> tuple[bool, float]:
        value = row["episode_return_mean"]
        return (not math.isfinite(value), -value if math.isfinite(value) else 0.0)

    return sorted(rows, key=rank)


def rl_main(args: argparse.Namespace) -> list[dict[str, Any]]:
    from ray import tune
    from ray.rllib.algorithms.ppo import PPO
    from ray.tune.schedulers import ASHAScheduler

    from train.rllib import PPO_DEFAULTS, episode_steps, init_ray

    os.environ.setdefault("OMP_NUM_THREADS", "1")
    init_ray(args.address, args.num_cpus)
    batch = int(
        args.hyperparameters.get(
            "train_batch_size_per_learner", PPO_DEFAULTS["train_batch_size_per_learner"]
        )
    )
    max_iterations = max(1, math.ceil(args.timesteps / batch))
    per_env = batch // (max(1, args.num_env_runners) * args.num_envs_per_runner)
    length = episode_steps(args.env, args.env_kwargs)
    if per_env < length:
        # RLlib reports no episode return before an episode ends, and ASHA needs one.
        raise SystemExit(
            f"--kind rl: each env samples {per_env} steps per iteration, fewer than an "
            f"episode ({length}); raise train_batch_size_per_learner or use fewer envs"
        )
    out = Path(args.out)
    tuner = tune.Tuner(
        PPO,
        param_space=rl_param_space(args),
        tune_config=tune.TuneConfig(
            metric=RL_METRIC,
            mode="max",
            num_samples=args.random or 1,
            scheduler=ASHAScheduler(
                time_attr="training_iteration",
                max_t=max_iterations,
                grace_period=min(args.grace_period, max_iterations),
                reduction_factor=2,
            ),
        ),
        run_config=tune.RunConfig(
            name="rl",
            storage_path=str((out / "tune").resolve()),
            stop={"num_env_steps_sampled_lifetime": args.timesteps},
            verbose=1,
        ),
    )
    grid = tuner.fit()
    rows = rl_rows(grid, max_iterations, args.timesteps)
    write_csv(rows, out / "rl.csv")
    print(f"{'lr':>10} {'entropy':>8} {'iters':>5} {'steps':>8} {'return':>9}  early stop")
    for r in rows:
        print(
            f"{r['lr']:10.2e} {r['entropy_coeff']:8.4f} {r['iterations']:5d} "
            f"{r['env_steps']:8d} {r['episode_return_mean']:9.3f}  "
            f"{'yes' if r['stopped_early'] else 'no'} {r['error']}"
        )
    print(f"→ {out / 'rl.csv'}")
    return rows


# --- command line -------------------------------------------------------------------------------


def floats(text: str) -> list[float]:
    return [float(v) for v in text.split(",") if v.strip()]


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--kind", choices=("rl", "design"), required=True)
    p.add_argument("--out", default="sweep-out")
    p.add_argument("--address", default=None, help="Ray cluster address (HOST:6379 or auto)")
    p.add_argument("--num-cpus", type=int, default=None, help="CPUs of a local cluster")
    d = p.add_argument_group("design")
    d.add_argument("--wing-area", type=floats, default=[1.0, 2.0, 4.0])
    d.add_argument("--joint-limit", type=floats, default=[20.0, 30.0, 45.0])
    d.add_argument("--amplitude", type=floats, default=[0.2, 0.3])
    d.add_argument("--frequency", type=floats, default=[2.0, 2.5])
    d.add_argument("--duration", type=float, default=30.0, help="simulated seconds")
    d.add_argument("--window", type=float, default=20.0, help="averaging window (s)")
    d.add_argument("--dt", type=float, default=None, help="physics step (s)")
    d.add_argument("--dispersion", action="store_true", help="k = ω²/g instead of the config's")
    d.add_argument("--backend", choices=("tune", "tasks"), default="tune")
    d.add_argument("--serial", action="store_true", help="run in this process, without Ray")
    r = p.add_argument_group("rl")
    r.add_argument("--env", default="WaveGliderWings-v0")
    r.add_argument("--env-kwargs", type=json.loads, default={})
    r.add_argument("--lr", type=floats, default=[1e-4, 3e-4, 1e-3])
    r.add_argument("--entropy-coeff", type=floats, default=[0.0, 0.01])
    r.add_argument("--random", type=int, default=0, help="N random samples instead of the grid")
    r.add_argument("--timesteps", type=int, default=100_000, help="env steps per trial")
    r.add_argument("--grace-period", type=int, default=2, help="ASHA: iterations before a stop")
    r.add_argument("--num-env-runners", type=int, default=0)
    r.add_argument("--num-envs-per-runner", type=int, default=8)
    r.add_argument("--env-threads", type=int, default=1)
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--hyperparameters", type=json.loads, default={})
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> list[dict[str, Any]]:
    args = parse_args(argv)
    return design_main(args) if args.kind == "design" else rl_main(args)


if __name__ == "__main__":
    main()
