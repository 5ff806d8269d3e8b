"""Evaluates trained models and the baselines on every id's held-out set.

    python -m train.evaluate --out DIR [--models train/results] [--env ID ...] [--episodes 4]
                             [--no-progress]

Writes ``DIR/summary.json``, with per env id the main metric, its 95 % interval, the energy
and the reward of every policy, learned and classical (``summary["envs"][id]``), the plots
(``speed_per_sea.png``, ``learned_limits.png`` for the v0 ids, ``metric_per_episode.png``
and ``learned_vs_controller.png`` for the others, ``learning_curves.png`` from the runs'
``curve.json``, :mod:`train.curves`) and ``DIR/summary.md`` (the tables of
README.md and docs/training.md, :func:`train.report.markdown`), and prints one aligned table
per id with its comparison line and then the README's table. Each held-out run shows a
progress bar of its steps on a terminal (``--no-progress``: none).

- Learned runs are the folders ``<models>/<run>/`` with ``model.zip``, ``vecnormalize.pkl``
  and ``run.json`` (which names the env id); the v0 runs ``ppo_wings`` and
  ``ppo_propeller``.
- Every policy of every id plays the id's held-out set through the one harness,
  :func:`train.harness.run_held_out` (the sets are the data of ``train.harness.HELD_OUT``),
  and is scored on the id's main metric; learned runs are loaded by
  :func:`train.harness.load_policy`, as the replay loads them.
- The v0 ids (six held-out sea states, ``--episodes`` each) compare the learned runs with
  the fixed settings (:mod:`train.baselines`) and the heading holds of
  :mod:`waveglider.controllers` (gains from ``<models>/controllers.json`` or the committed
  one, tuned by :mod:`train.controllers`).
- The other ids (held-out seeds 900 000 …: 32 transit, 16 waypoint and 16 station episodes
  on the first ids, 256, 64 and 64 on the fast ids) compare them with the controllers of
  :mod:`waveglider.controllers` tuned by :mod:`train.guidance` (gains from
  ``<models>/guidance.json`` or the committed one; on the fast ids both stages of their
  tuning, ``*_plain`` and the second stage, each played on the env it was tuned on), the same
  controllers at the search's starting point (``*_first_guess``) and, for transit, the best
  fixed stop limit and its per-episode oracle. Every policy plays the env its run or tuning
  used (``env_kwargs``: e.g. its motion history). ``--subset``: the fast ids on the first
  episodes of their sets only (:data:`SUBSET`, the main job's).

``--env`` limits the evaluation to some ids (the v0 ids are evaluated together).
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

import waveglider
from train import guidance, harness, report
from train.baselines import baseline_summaries
from train.committed import COMMITTED, tuned_guidance
from train.controllers import env_of
from train.harness import Episode, Policy, load_policy, run_held_out, sea_summary
from waveglider import controllers
from waveglider.controllers import HeadingHoldGains as Gains
from waveglider.controllers import heading_hold_policy as policy_of
from waveglider.policy import NETWORK_FILE, STUDENT_FILE
from waveglider.policy import read_run as load_policy_run

LEARNED_RUNS = {"ppo_wings": False, "ppo_propeller": True}
"""Run name → whether it commands the propeller."""


def tuned_controllers(models: Path) -> dict[str, dict]:
    """Controller name → its tuned entry (gains, training score, evaluations)."""
    for path in (models / "controllers.json", COMMITTED / "controllers.json"):
        if path.exists():
            tuned = json.loads(path.read_text())
            return {name: entry for by_env in tuned.values() for name, entry in by_env.items()}
    print("note: no tuned controllers found, skipped")
    return {}


V0_IDS = ("WaveGliderWings-v0", "WaveGlider-v0")
"""The ids whose sea is a reset option, evaluated together (``summary["policies"]``)."""

FAST_IDS = (
    "WaveGliderWings-v2",
    "WaveGlider-v2",
    "WaveGliderWaypoint-v1",
    "WaveGliderStation-v1",
)
"""The fast ids (main metric: the episode return)."""

TETHERED_IDS = (
    "WaveGliderTethered-v0",
    "WaveGliderTetheredWaypoint-v0",
    "WaveGliderTetheredStation-v0",
)
"""The tethered glider's ids (main metric: the episode return)."""

TASK_IDS = (
    "WaveGliderWings-v1",
    "WaveGlider-v1",
    "WaveGliderWaypoint-v0",
    "WaveGliderStation-v0",
    *FAST_IDS,
    *TETHERED_IDS,
)
"""The ids evaluated one by one against the tuned controllers of :mod:`train.guidance`."""

SUBSET = {
    "WaveGliderWings-v2": 64,
    "WaveGlider-v2": 64,
    "WaveGliderWaypoint-v1": 16,
    "WaveGliderStation-v1": 16,
    "WaveGliderTethered-v0": 64,
    "WaveGliderTetheredWaypoint-v0": 16,
    "WaveGliderTetheredStation-v0": 16,
}
"""The held-out episodes the main job plays on the fast ids (``--subset``: the first of each
set; the full sets are ``train.harness.HELD_OUT``'s, the committed summary's)."""

FIXED_LIMITS_DEG = tuple(range(0, 71, 10))
"""The grid of the transit ids' fixed-limit baseline (deg, no thrust; up to each id's largest
stop)."""


def run_env_kwargs(run_dir: Path) -> dict[str, Any]:
    """The env arguments a saved run trained with (its ``run.json``, or a distilled
    student's ``student.json``), which its policy must be played with (e.g.
    ``motion_history``)."""
    return dict(load_policy_run(run_dir).env_kwargs)


def learned_runs(models: Path) -> dict[str, str]:
    """Run name → env id, for every saved run under ``models``: the SB3 runs (``run.json``
    with ``model.zip`` and ``vecnormalize.pkl``) and the distilled students of the sensed
    observation (``student.json`` with ``network.npz``, :mod:`train.distill`)."""
    runs = {}
    for run_json in sorted(models.glob("*/run.json")):
        run_dir = run_json.parent
        if (run_dir / "model.zip").exists() and (run_dir / "vecnormalize.pkl").exists():
            runs[run_dir.name] = json.loads(run_json.read_text())["env_id"]
    for student in sorted(models.glob(f"*/{STUDENT_FILE}")):
        record = json.loads(student.read_text())
        # A student that reads the privileged channel, or a sensor the default observation
        # lacks, is no row of the summary (its record holds its numbers).
        plain = not record.get("privileged") and not record.get("sensor")
        if (student.parent / NETWORK_FILE).exists() and plain:
            runs[student.parent.name] = record["env_id"]
    return dict(sorted(runs.items()))


def say(message: str) -> None:
    print(message, flush=True)


SHOW_PROGRESS = True
"""Whether held-out runs show a progress bar of their steps (``--no-progress`` turns it off;
bars only appear on a terminal, on stderr)."""


@contextlib.contextmanager
def steps_bar(label: str) -> Iterator[Callable[[int, int], None]]:
    """A ``progress(step, steps)`` callback for :func:`train.harness.run` that draws a bar of
    the episode steps played, removed when the run ends."""
    from tqdm import tqdm

    bar = None

    def update(step: int, steps: int) -> None:
        nonlocal bar
        if bar is None:
            bar = tqdm(
                total=steps,
                desc=label,
                unit="step",
                file=sys.stderr,
                leave=False,
                disable=None if SHOW_PROGRESS else True,  # None: only on a terminal
            )
        bar.update(step - bar.n)

    try:
        yield update
    finally:
        if bar is not None:
            bar.close()


def held_out_run(label: str, policy: Policy, env_id: str, episodes: int, **kwargs: Any):
    """:func:`train.harness.run_held_out` with a progress bar named ``label``."""
    with steps_bar(label) as progress:
        return run_held_out(policy, env_id, episodes, progress=progress, **kwargs)


def evaluate_task(
    env_id: str, models: Path, episodes: int | None = None
) -> tuple[dict[str, Any], dict[str, list[Episode]]]:
    """(the id's entry of ``summary["envs"]``, the recorded episodes of its learned runs and
    its controller)."""
    spec = waveglider.spec(env_id)
    n = episodes or harness.held_out(env_id).episodes
    policies: dict[str, dict[str, Any]] = {}
    recorded: dict[str, list[Episode]] = {}
    seas: list[dict[str, float]] = []

    def play(
        name: str,
        policy: Policy,
        learned: bool,
        record: bool = False,
        env_kwargs: dict[str, Any] | None = None,
        **extra: Any,
    ):
        started = time.perf_counter()
        kwargs = env_kwargs or {}
        stats = held_out_run(f"{env_id} {name}", policy, env_id, n, record=record, **kwargs)
        if kwargs:
            extra = {"env_kwargs": kwargs, **extra}
        if not seas:
            seas.extend(e.sea for e in stats)
        policies[name] = {"learned": learned, **harness.summarize(stats), **extra}
        if record:
            recorded[name] = stats
        p = policies[name]
        say(
            f"  {env_id} {name}: {p['metric']:.4f} [{p['ci95'][0]:.4f}, {p['ci95'][1]:.4f}]"
            f" ({time.perf_counter() - started:.0f} s)"
        )
        return stats

    say(f"evaluating {env_id}: {n} held-out episodes per policy")
    for run, run_env in learned_runs(models).items():
        if run_env == env_id:
            kwargs = run_env_kwargs(models / run)
            play(run, load_policy(models / run), True, record=True, env_kwargs=kwargs)
    tuned = tuned_guidance(models).get(env_id)
    if tuned:
        gains = controllers.guidance_gains(tuned["gains"])
        play(
            tuned["controller"],
            controllers.controller_policy(env_id, gains),
            False,
            record=True,
            env_kwargs=tuned.get("env_kwargs"),
            gains=tuned["gains"],
            evaluations=tuned["evaluations"],
        )
    if tuned and "plain_gains" in tuned:
        # The fast ids' first stage: the same law without the wave-motion terms.
        plain = controllers.guidance_gains(tuned["plain_gains"])
        play(
            tuned["plain_controller"],
            controllers.controller_policy(env_id, plain),
            False,
            gains=tuned["plain_gains"],
        )
    # The engineer's first guess, where the search starts: a tuned controller that does
    # worse on the held-out set than its starting point overfitted its tuning episodes, and
    # the learners are measured against the better of the two.
    kind = controllers.task_kind(env_id)
    first = guidance.START[kind]
    play(
        f"{controllers.CONTROLLERS[kind].__name__}_first_guess",
        controllers.controller_policy(env_id, first),
        False,
        gains=dataclasses.asdict(first),
    )
    if kind == "Transit":
        grid = {
            limit: held_out_run(
                f"{env_id} fixed {limit}°", controllers.fixed_policy(env_id, limit), env_id, n
            )
            for limit in FIXED_LIMITS_DEG
            if limit <= controllers.action_table(env_id)[0][2]
        }
        speeds = {k: harness.summarize(v)["metric"] for k, v in grid.items()}
        best = max(speeds, key=speeds.__getitem__)
        policies["best_fixed"] = {
            "learned": False,
            **harness.summarize(grid[best]),
            "limit_deg": best,
            "grid_metric": {str(k): v for k, v in speeds.items()},
        }
        oracle = [max((grid[k][i] for k in grid), key=lambda e: e.metric) for i in range(n)]
        policies["best_fixed_per_episode"] = {
            "learned": False,
            **harness.summarize(oracle),
            "note": "the best grid limit of each episode, chosen after the fact (an oracle)",
        }
        say(f"  {env_id} best_fixed: {speeds[best]:.4f} at {best}°")
    entry = {
        "metric": spec["metric"],
        "lower_is_better": spec["lower_is_better"],
        "held_out": harness.held_out(env_id).describe(n),
        "policies": policies,
    }
    entry.update(comparison(entry, kind == "Waypoint"))
    if (ceiling := planner_ceiling(env_id, models, entry)) is not None:
        entry["planner"] = ceiling
    if (realistic := planner_ceiling(env_id, models, entry, SPECTRUM_FILE)) is not None:
        entry["planner_spectrum"] = realistic
    entry["significant_height_m"] = [s["significant_height_m"] for s in seas]
    entry["peak_period_s"] = [s["peak_period_s"] for s in seas]
    return entry, recorded


SPECTRUM_FILE = "planner_spectrum.json"
"""The realistic planner's results (``python -m train.planner --knows spectrum``)."""


def planner_ceiling(
    env_id: str, models: Path, entry: dict[str, Any], file: str = "planner.json"
) -> dict[str, Any] | None:
    """The id's ceiling, the planner that knows the sea (``planner.json`` of ``models`` or the
    committed one, made by :mod:`train.planner`), on the first episodes both it and the
    policies played: its metric, paired against the best classical law, the headroom (its
    mean less the law's) and the share of it the best learned policy takes. With ``file``
    :data:`SPECTRUM_FILE`, the same for the realistic planner that knows only the sea's
    spectrum (its headroom may be negative: then no share)."""
    for path in (models / file, COMMITTED / file):
        if path.exists():
            planned = json.loads(path.read_text()).get(env_id)
            break
    else:
        return None
    if planned is None or not entry.get("best_learned") or not entry.get("best_classical"):
        return None
    learned = entry["policies"][entry["best_learned"]]["metric_per_episode"]
    classical = entry["policies"][entry["best_classical"]]["metric_per_episode"]
    n = min(len(planned["metric_per_episode"]), len(classical))
    ceiling = planned["metric_per_episode"][:n]
    mean = float(np.mean(ceiling))
    headroom = mean - float(np.mean(classical[:n]))
    gained = float(np.mean(learned[:n])) - float(np.mean(classical[:n]))
    keep = ("name", "options", "env_kwargs", "seconds", "control_steps_per_s", "episodes")
    return {
        **{k: planned[k] for k in keep},
        "held_out": harness.held_out(env_id).describe(n),
        "n": n,
        "metric": mean,
        "ci95": harness.mean_ci95(ceiling)[1],
        "metric_per_episode": ceiling,
        "paired_vs_classical": harness.paired(ceiling, classical[:n], entry["lower_is_better"]),
        "headroom": headroom,
        "learned_share": gained / headroom if headroom > 0 else None,
    }


def comparison(entry: dict[str, Any], waypoints: bool = False) -> dict[str, Any]:
    """The best learned and the best classical policy of an id, and the learned one's gain
    on the main metric (positive: learning is better)."""
    lower = entry["lower_is_better"]
    ps = entry["policies"]

    def best(learned: bool) -> str | None:
        names = [
            k
            for k, p in ps.items()
            if p["learned"] == learned and "oracle" not in p.get("note", "")
        ]
        winner = None
        for k in names:
            if winner is None or harness.better(ps[k], ps[winner], lower, waypoints):
                winner = k
        return winner

    learned, classical = best(True), best(False)
    out: dict[str, Any] = {"best_learned": learned, "best_classical": classical}
    if learned and classical:
        a, b = ps[learned]["metric"], ps[classical]["metric"]
        gain = (b - a) / abs(b) if lower else (a - b) / abs(b)
        out["learned_gain"] = gain if b != 0 else None
    per_episode = "metric_per_episode"
    if learned and classical and per_episode in ps[learned] and per_episode in ps[classical]:
        # The same held-out episodes for both: the paired difference and its interval.
        out["paired"] = {
            "learned": learned,
            "classical": classical,
            **harness.paired(ps[learned][per_episode], ps[classical][per_episode], lower),
        }
    return out


def evaluate_all(models: Path, episodes: int | None = None) -> tuple[dict, dict]:
    """The v0 ids, on their held-out set (``episodes`` per sea state, default the set's):
    (summary, learned episodes by run)."""
    held_out = harness.V0_HELD_OUT
    episodes = episodes or held_out.episodes
    seas = held_out.seas()
    policies: dict[str, Any] = {}
    learned: dict[str, list[Episode]] = {}
    run_env: dict[str, str] = {}
    runs = dict(LEARNED_RUNS)
    runs.update(
        {
            run: env_id == "WaveGlider-v0"
            for run, env_id in learned_runs(models).items()
            if env_id in V0_IDS
        }
    )
    for run, propeller in runs.items():
        run_dir = models / run
        if not (run_dir / "model.zip").exists():
            print(f"note: no model at {run_dir}, skipped")
            continue
        run_env[run] = env_of(propeller)
        stats = held_out_run(run, load_policy(run_dir), run_env[run], episodes, record=True)
        learned[run] = stats
        policies[run] = sea_summary(stats)
        say(f"  {run}: {policies[run]['mean_speed_m_s']:.4f} m/s")
    for name, entry in tuned_controllers(models).items():
        gains = Gains(**entry["gains"])
        propeller = name.endswith("_propeller")
        stats = held_out_run(name, policy_of(gains, propeller), env_of(propeller), episodes)
        policies[name] = {**sea_summary(stats), "gains": entry["gains"]}
        say(f"  {name}: {policies[name]['mean_speed_m_s']:.4f} m/s")
    say("  the fixed settings (a grid of 15 limits, 3 thrusts)")
    baselines = baseline_summaries(seas, episodes)
    grid = baselines.pop("grid_mean_speed_m_s")
    policies.update(baselines)
    summary: dict[str, Any] = {
        "policies": policies,
        "sea_states": seas,
        "episodes_per_sea": episodes,
        "fixed_limit_grid_mean_speed_m_s": grid,
    }
    summary["envs"] = by_env(policies, run_env)
    for env_id, entry in summary["envs"].items():
        entry["held_out"] = harness.held_out(env_id).describe(episodes)
        entry.update(comparison(entry))
    best = policies["best_fixed"]["mean_speed_m_s"]
    if "ppo_wings" in policies and best > 0:
        summary["ppo_wings_gain_over_best_fixed"] = (
            policies["ppo_wings"]["mean_speed_m_s"] / best - 1
        )
    return summary, learned


PROPELLER_POLICIES = {"ppo_propeller", "propeller_only"}
"""Policies that command the propeller (the others are wings-only), besides `*_propeller`."""


def by_env(policies: dict[str, Any], learned: dict[str, str]) -> dict[str, Any]:
    """The v0 policies grouped per env id in the project's summary shape: the main metric
    (mean speed made good against the waves), and per policy whether it was learned, the
    metric with its 95 % interval, the propeller energy and the reward per episode.
    ``learned`` maps each learned run to its env id."""
    envs: dict[str, Any] = {}
    for name, p in policies.items():
        propeller = name in PROPELLER_POLICIES or name.endswith("_propeller")
        env_id = learned.get(name, "WaveGlider-v0" if propeller else "WaveGliderWings-v0")
        entry = envs.setdefault(
            env_id,
            {
                "metric": waveglider.spec(env_id)["metric"],
                "lower_is_better": False,
                "policies": {},
            },
        )
        entry["policies"][name] = {
            "learned": name in learned,
            "metric": p["mean_speed_m_s"],
            "ci95": p["ci95"],
            "energy_j": p["energy_j"],
            "reward": p["reward"],
        }
        if name == "best_fixed_per_sea":
            entry["policies"][name]["note"] = "the best grid limit of each sea, an oracle"
    return envs


def table(summary: dict[str, Any]) -> str:
    """The v0 policies (speed, interval, energy, reward), columns as wide as their longest
    cell, then each v0 id's comparison line (:func:`train.report.comparison_line`)."""
    rows = []
    for name, p in summary["policies"].items():
        lo, hi = p["ci95"]
        extra = ""
        if "limit_deg" in p:
            extra = f"(limit {p['limit_deg']}°)"
        if "thrust_n" in p:
            extra = f"(thrust {p['thrust_n']} N, stops closed)"
        if "gains" in p:
            extra = "(tuned on training seas)"
        rows.append(
            [
                name,
                f"{p['mean_speed_m_s']:+.4f}",
                f"[{lo:+.4f}, {hi:+.4f}]",
                f"{p['energy_j']:.1f}",
                f"{p['reward']:+.3f}",
                extra,
            ]
        )
    header = ["policy", "speed (m/s)", "95 % interval", "energy (J)", "reward", ""]
    lines = [report.text_table(header, rows, right={1, 3, 4})]
    for env_id in V0_IDS:
        line = report.comparison_line(summary.get("envs", {}).get(env_id, {}))
        if line:
            lines.append(f"{env_id}: {line}")
    return "\n".join(lines)


def wave_phase(episode: Episode) -> np.ndarray:
    """The observed wave phase at the hull (rad) at each recorded step of a v0 episode."""
    obs = np.asarray(episode.observations)
    names = [o["name"] for o in waveglider.spec(episode.env_id)["observation"]]
    return np.arctan2(obs[:, names.index("sin_wave_phase")], obs[:, names.index("cos_wave_phase")])


def plot(summary: dict[str, Any], learned: dict[str, list[Episode]], out: Path) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    seas = summary["sea_states"]
    labels = [f"A={s['amplitude_m']:.2f}\nω={s['frequency_rad_s']:.2f}" for s in seas]
    fig = Figure(figsize=(10, 4.5), dpi=120)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    names = list(summary["policies"])
    width = 0.8 / len(names)
    x = np.arange(len(seas))
    for k, name in enumerate(names):
        ax.bar(x + k * width, summary["policies"][name]["speed_per_sea_m_s"], width, label=name)
    ax.set_xticks(x + 0.4 - width / 2, labels, fontsize=8)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_ylabel("mean countercurrent speed (m/s)")
    ax.set_title("Speed per held-out sea state (A in m, ω in rad/s)")
    ax.legend(fontsize=7, ncol=3)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "speed_per_sea.png")

    if "ppo_wings" not in learned:
        return
    fig = Figure(figsize=(10, 4.5), dpi=120)
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2, sharey=True)
    for wing, ax in enumerate(axes):
        for s, label in enumerate(labels):
            episodes = [e for e in learned["ppo_wings"] if e.sea_index == s]
            phase = np.concatenate([wave_phase(e) for e in episodes])
            limit = np.concatenate([[(a[wing] + 1) * 35.0 for a in e.actions] for e in episodes])
            ax.scatter(np.degrees(phase), limit, s=3, alpha=0.5, label=label.replace("\n", " "))
        ax.set_xlabel("wave phase at the hull θ (deg)")
        ax.set_title(f"ppo_wings: commanded limit of wing {wing + 1}")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("commanded stop angle (deg)")
    axes[1].legend(fontsize=7, markerscale=3)
    fig.tight_layout()
    fig.savefig(out / "learned_limits.png")


def task_table(env_id: str, entry: dict[str, Any]) -> str:
    """One id's policies (metric, interval, energy, reward), columns as wide as their longest
    cell, and its comparison line (:func:`train.report.comparison_line`)."""
    lower = " (lower is better)" if entry["lower_is_better"] else ""
    rows = []
    for name, p in entry["policies"].items():
        lo, hi = p["ci95"]
        tag = " (learned)" if p["learned"] else ""
        extra = (
            f"completed {100 * p['completion_rate']:.0f} %, {p['time_s']:.0f} s"
            if "time_s" in p
            else ""
        )
        rows.append(
            [
                name + tag,
                f"{p['metric']:.4f}",
                f"[{lo:.4f}, {hi:.4f}]",
                f"{p['energy_j']:.1f}",
                f"{p['reward']:.2f}",
                extra,
            ]
        )
    header = ["policy", "metric", "95 % interval", "energy (J)", "reward", ""]
    table_text = report.text_table(header, rows, right={1, 3, 4})
    lines = [f"{env_id}: {entry['metric']}{lower}, held-out {entry['held_out']}"]
    lines += ["  " + line for line in table_text.splitlines()]
    if line := report.comparison_line(entry):
        lines.append("  " + line)
    return "\n".join(lines)


def plot_tasks(
    summary: dict[str, Any],
    recorded: dict[str, dict[str, list[Episode]]],
    out: Path,
) -> list[Path]:
    """The main metric per held-out episode (ordered by Hs) for every policy of every
    irregular-sea id, and what the learned policy commands against the sensed heave rate
    beside the tuned controller."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    ids = [i for i in TASK_IDS if i in summary["envs"]]
    if not ids:
        return []
    written = []
    fig = Figure(figsize=(12, 3.2 * len(ids)), dpi=110)
    FigureCanvasAgg(fig)
    axes = fig.subplots(len(ids), 1, squeeze=False)[:, 0]
    for ax, env_id in zip(axes, ids, strict=True):
        entry = summary["envs"][env_id]
        heights = np.asarray(entry["significant_height_m"])
        order = np.argsort(heights)
        for name, p in entry["policies"].items():
            values = np.asarray(p["metric_per_episode"])[order]
            style = "-o" if p["learned"] else "--."
            ax.plot(np.arange(len(values)), values, style, ms=3, lw=1, label=name)
        every = max(1, len(order) // 32)  # at most 32 labels
        ticks = np.arange(0, len(order), every)
        ax.set_xticks(ticks, [f"{heights[order[k]]:.2f}" for k in ticks], fontsize=6)
        ax.set_xlabel("held-out episode, by its significant wave height Hs (m)")
        ax.set_ylabel(entry["metric"], fontsize=8)
        ax.set_title(env_id, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=4)
    fig.tight_layout()
    fig.savefig(out / "metric_per_episode.png")
    written.append(out / "metric_per_episode.png")

    pairs = [
        (i, r)
        for i in ids
        for r in recorded.get(i, {})
        if summary["envs"][i]["policies"][r]["learned"]
    ]
    if not pairs:
        return written
    fig = Figure(figsize=(4 * len(pairs), 3.6), dpi=110)
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, len(pairs), squeeze=False)[0]
    for ax, (env_id, run) in zip(axes, pairs, strict=True):
        ix = controllers.layout(env_id)
        _, low, high = controllers.action_table(env_id)[0]  # limit1
        policies = summary["envs"][env_id]["policies"]
        controller = next((k for k in recorded[env_id] if not policies[k]["learned"]), None)
        for name, color in ((run, "C0"), (controller, "C1")):
            if name is None:
                continue
            eps = recorded[env_id][name][:4]
            heave = np.concatenate([[o[ix["heave_rate"]] for o in e.observations] for e in eps])
            limit = np.concatenate(
                [[low + (a[0] + 1) / 2 * (high - low) for a in e.actions] for e in eps]
            )
            ax.scatter(heave, limit, s=2, alpha=0.4, color=color, label=name)
        ax.set_xlabel("sensed heave rate (m/s)")
        ax.set_ylabel("commanded stop of wing 1 (deg)")
        ax.set_title(env_id, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, markerscale=4)
    fig.tight_layout()
    fig.savefig(out / "learned_vs_controller.png")
    written.append(out / "learned_vs_controller.png")
    return written


def main(argv: list[str] | None = None) -> dict[str, Any]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument(
        "--models",
        default=str(Path(__file__).parent / "results"),
        help="folder of trained runs (default: the committed train/results)",
    )
    p.add_argument(
        "--env",
        action="append",
        choices=[*V0_IDS, *TASK_IDS],
        help="evaluate only this id (repeatable; default: every id)",
    )
    p.add_argument("--episodes", type=int, default=4, help="v0: episodes per sea state")
    p.add_argument(
        "--task-episodes", type=int, help="other ids: held-out episodes (default: per id)"
    )
    p.add_argument(
        "--subset",
        action="store_true",
        help="the fast ids on the first episodes of their held-out sets only (SUBSET; the "
        "main job's, to keep it short)",
    )
    p.add_argument("--no-progress", dest="progress", action="store_false", help="no bars")
    args = p.parse_args(argv)
    global SHOW_PROGRESS
    SHOW_PROGRESS = args.progress
    import torch

    # One torch thread: the env batch takes the cores, and the policies' numbers do not
    # depend on how a matrix product is split between threads.
    torch.set_num_threads(1)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    models = Path(args.models)
    wanted = args.env or [*V0_IDS, *TASK_IDS]
    summary: dict[str, Any] = {"envs": {}}
    learned: dict[str, list[Episode]] = {}
    if any(i in V0_IDS for i in wanted):
        say("evaluating the v0 ids on 6 held-out sea states")
        summary, learned = evaluate_all(models, args.episodes)
    recorded = {}
    for env_id in TASK_IDS:
        if env_id in wanted:
            n = args.task_episodes or (SUBSET.get(env_id) if args.subset else None)
            entry, recorded[env_id] = evaluate_task(env_id, models, n)
            summary["envs"][env_id] = entry
    with open(out / "summary.json", "w") as f:
        json.dump(summary, f, indent=2)
    if "policies" in summary:
        plot(summary, learned, out)
        print(table(summary))
    for env_id in TASK_IDS:
        if env_id in summary["envs"]:
            print(task_table(env_id, summary["envs"][env_id]))
    written = plot_tasks(summary, recorded, out)
    from train import curves

    if figure := curves.plot(models, out):  # the runs' learning curves (train/curves.py)
        written.append(figure)
    if summary.get("envs"):
        print()
        print(report.block(summary), end="")
        written.append(report.write_markdown(out, summary))
    print(f"wrote {out / 'summary.json'}, {', '.join(str(w) for w in written)}")
    return summary


if __name__ == "__main__":
    main()
