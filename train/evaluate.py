"""Evaluates trained models and the baselines on the held-out sea states.

    python -m train.evaluate --out DIR [--models train/results] [--episodes 4]

Writes ``DIR/summary.json`` (mean countercurrent speed with 95 % interval, energy and reward
per policy), ``DIR/speed_per_sea.png`` and ``DIR/learned_limits.png``, and prints the table.
Models are ``<models>/<run>/model.zip`` with ``vecnormalize.pkl`` beside it, for the runs
``ppo_wings`` and ``ppo_propeller`` (missing ones are skipped with a note). The classical
controllers of :mod:`train.controllers` are evaluated with the gains tuned on the training
seas, from ``<models>/controllers.json`` or else the committed ``train/results`` one
(``python -m train.controllers`` re-tunes them).
"""

from __future__ import annotations

import argparse
import json
import pickle
from pathlib import Path
from typing import Any

import numpy as np

from train.baselines import baseline_summaries
from train.controllers import Gains, policy_of
from train.harness import EpisodeStats, Policy, evaluate, held_out_sea_states, summarize

COMMITTED = Path(__file__).parent / "results"
"""The committed models, tuned gains and results."""

LEARNED_RUNS = {"ppo_wings": False, "ppo_propeller": True}
"""Run name → whether it commands the propeller."""


def load_policy(run_dir: Path) -> Policy:
    """The deterministic policy of a saved run, with its observation normalisation."""
    from stable_baselines3 import PPO, SAC

    algo = SAC if run_dir.name.startswith("sac") else PPO
    model = algo.load(run_dir / "model.zip", device="cpu")
    with open(run_dir / "vecnormalize.pkl", "rb") as f:
        normalizer = pickle.load(f)
    mean, var = normalizer.obs_rms.mean, normalizer.obs_rms.var
    clip, eps = normalizer.clip_obs, normalizer.epsilon

    def policy(obs: np.ndarray) -> np.ndarray:
        normalized = np.clip((obs - mean) / np.sqrt(var + eps), -clip, clip)
        actions, _ = model.predict(normalized.astype(np.float32), deterministic=True)
        return actions

    return policy


def tuned_controllers(models: Path) -> dict[str, dict]:
    """Controller name → its tuned entry (gains, training score, evaluations)."""
    for path in (models / "controllers.json", COMMITTED / "controllers.json"):
        if path.exists():
            tuned = json.loads(path.read_text())
            return {name: entry for by_env in tuned.values() for name, entry in by_env.items()}
    print("note: no tuned controllers found, skipped")
    return {}


def evaluate_all(models: Path, episodes: int, sea_count: int = 6) -> tuple[dict, dict]:
    """(summary, learned episode stats by run)."""
    seas = held_out_sea_states(sea_count)
    policies: dict[str, Any] = {}
    learned: dict[str, list[EpisodeStats]] = {}
    for run, propeller in LEARNED_RUNS.items():
        run_dir = models / run
        if not (run_dir / "model.zip").exists():
            print(f"note: no model at {run_dir}, skipped")
            continue
        stats = evaluate(
            load_policy(run_dir), seas, episodes, propeller=propeller, record_actions=True
        )
        learned[run] = stats
        policies[run] = summarize(stats)
    for name, entry in tuned_controllers(models).items():
        gains = Gains(**entry["gains"])
        propeller = name.endswith("_propeller")
        stats = evaluate(policy_of(gains, propeller), seas, episodes, propeller=propeller)
        policies[name] = {**summarize(stats), "gains": entry["gains"]}
    baselines = baseline_summaries(seas, episodes)
    grid = baselines.pop("grid_mean_speed_m_s")
    policies.update(baselines)
    summary: dict[str, Any] = {
        "policies": policies,
        "sea_states": seas,
        "episodes_per_sea": episodes,
        "fixed_limit_grid_mean_speed_m_s": grid,
    }
    summary["envs"] = by_env(policies)
    best = policies["best_fixed"]["mean_speed_m_s"]
    if "ppo_wings" in policies and best > 0:
        summary["ppo_wings_gain_over_best_fixed"] = (
            policies["ppo_wings"]["mean_speed_m_s"] / best - 1
        )
    return summary, learned


PROPELLER_POLICIES = {"ppo_propeller", "propeller_only"}
"""Policies that command the propeller (the others are wings-only), besides `*_propeller`."""


def by_env(policies: dict[str, Any]) -> dict[str, Any]:
    """The policies grouped per env id in the project's summary shape: the main metric (mean
    speed made good against the waves), and per policy whether it was learned, the metric
    with its 95 % interval, the propeller energy and the reward per episode."""
    envs: dict[str, Any] = {}
    for name, p in policies.items():
        propeller = name in PROPELLER_POLICIES or name.endswith("_propeller")
        env_id = "WaveGlider-v0" if propeller else "WaveGliderWings-v0"
        entry = envs.setdefault(
            env_id,
            {
                "metric": "mean speed made good against the waves (m/s)",
                "lower_is_better": False,
                "policies": {},
            },
        )
        entry["policies"][name] = {
            "learned": name in LEARNED_RUNS,
            "metric": p["mean_speed_m_s"],
            "ci95": p["ci95"],
            "energy_j": p["energy_j"],
            "reward": p["reward"],
        }
    return envs


def table(summary: dict[str, Any]) -> str:
    rows = [
        "policy                            speed (m/s)   95 % interval        energy (J)   reward"
    ]
    for name, p in summary["policies"].items():
        lo, hi = p["ci95"]
        extra = ""
        if "limit_deg" in p:
            extra = f"  (limit {p['limit_deg']}°)"
        if "thrust_n" in p:
            extra = f"  (thrust {p['thrust_n']} N, stops closed)"
        if "gains" in p:
            extra = "  (tuned on training seas)"
        rows.append(
            f"{name:<33} {p['mean_speed_m_s']:+.4f}      [{lo:+.4f}, {hi:+.4f}]"
            f"   {p['energy_j']:9.1f}   {p['reward']:+.3f}{extra}"
        )
    if "ppo_wings_gain_over_best_fixed" in summary:
        rows.append(
            f"ppo_wings vs best fixed limit: {100 * summary['ppo_wings_gain_over_best_fixed']:+.0f} %"
        )
    return "\n".join(rows)


def plot(summary: dict[str, Any], learned: dict[str, list[EpisodeStats]], out: Path) -> None:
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
            phase = np.concatenate([e.phases for e in episodes])
            limit = np.concatenate([[(a[wing] + 1) * 35.0 for a in e.actions] for e in episodes])
            ax.scatter(np.degrees(phase), limit, s=3, alpha=0.5, label=label.replace("\n", " "))
        ax.set_xlabel("wave phase at the hull θ (deg)")
        ax.set_title(f"ppo_wings: commanded limit of wing {wing + 1}")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("commanded stop angle (deg)")
    axes[1].legend(fontsize=7, markerscale=3)
    fig.tight_layout()
    fig.savefig(out / "learned_limits.png")


def main(argv: list[str] | None = None) -> dict[str, Any]:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument(
        "--models",
        default=str(Path(__file__).parent / "results"),
        help="folder of trained runs (default: the committed train/results)",
    )
    p.add_argument("--episodes", type=int, default=4, help="episodes per sea state")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    summary, learned = evaluate_all(Path(args.models), args.episodes)
    with open(out / "summary.json", "w") as f:
        json.dump(summary, f, indent=2)
    plot(summary, learned, out)
    print(table(summary))
    print(f"wrote {out / 'summary.json'}, {out / 'speed_per_sea.png'}")
    return summary


if __name__ == "__main__":
    main()
