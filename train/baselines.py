"""The fixed-setting baselines of the evaluation: the paper's 20°, the best fixed symmetric
limit (grid search), the best fixed limit per sea state (an oracle of static settings), and
the propeller alone at a few thrust levels."""

from __future__ import annotations

from typing import Any

from train.harness import Episode, constant_policy, limit_action, run, sea_summary, thrust_action

LIMIT_GRID_DEG = tuple(range(0, 71, 5))
"""The grid of symmetric stop angles searched (deg)."""

THRUST_LEVELS_N = (0.5, 1.0, 2.0)
"""Thrust levels of the propeller-only baseline (N); the wings' stops are closed (0°)."""


def fixed_limit_runs(
    sea_states: list[dict[str, float]], episodes: int, **kwargs: Any
) -> dict[float, list[Episode]]:
    """Episodes of every symmetric limit of the grid, wings only (``WaveGliderWings-v0``)."""
    return {
        limit: run(
            constant_policy([limit_action(limit)] * 2),
            "WaveGliderWings-v0",
            episodes,
            seas=sea_states,
            **kwargs,
        )
        for limit in LIMIT_GRID_DEG
    }


def speed(stats: list[Episode]) -> float:
    return sea_summary(stats)["mean_speed_m_s"]


def baseline_summaries(
    sea_states: list[dict[str, float]], episodes: int, **kwargs: Any
) -> dict[str, dict[str, Any]]:
    """The summaries of every baseline, keyed as in ``summary.json``."""
    grid = fixed_limit_runs(sea_states, episodes, **kwargs)
    best_limit = max(grid, key=lambda limit: speed(grid[limit]))
    per_sea: list[Episode] = []
    per_sea_limits = []
    for s in range(len(sea_states)):
        best = max(grid, key=lambda limit: speed([e for e in grid[limit] if e.sea_index == s]))
        per_sea_limits.append(best)
        per_sea.extend(e for e in grid[best] if e.sea_index == s)
    propeller = {
        thrust: run(
            constant_policy([limit_action(0.0)] * 2 + [thrust_action(thrust)]),
            "WaveGlider-v0",
            episodes,
            seas=sea_states,
            **kwargs,
        )
        for thrust in THRUST_LEVELS_N
    }
    best_thrust = max(propeller, key=lambda t: sea_summary(propeller[t])["reward"])
    return {
        "paper_fixed_20deg": sea_summary(grid[20]),
        "best_fixed": {**sea_summary(grid[best_limit]), "limit_deg": best_limit},
        "best_fixed_per_sea": {**sea_summary(per_sea), "limit_deg_per_sea": per_sea_limits},
        "propeller_only": {
            **sea_summary(propeller[best_thrust]),
            "thrust_n": best_thrust,
            "mean_speed_per_thrust_m_s": {
                str(t): sea_summary(v)["mean_speed_m_s"] for t, v in propeller.items()
            },
        },
        "grid_mean_speed_m_s": {str(k): speed(v) for k, v in grid.items()},
    }
