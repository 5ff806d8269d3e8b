"""Gymnasium registration of every id the Rust core defines (``waveglider._core.env_ids()``)."""

from __future__ import annotations

from waveglider import _core

ENTRY_POINTS = {
    "WaveGlider-v0": "waveglider.env:WaveGliderEnv",
    "WaveGliderWings-v0": "waveglider.env:WaveGliderEnv",
    "WaveGlider-v1": "waveglider.tasks:WaveGliderTransitEnv",
    "WaveGliderWings-v1": "waveglider.tasks:WaveGliderTransitEnv",
    "WaveGliderWaypoint-v0": "waveglider.tasks:WaveGliderWaypointEnv",
    "WaveGliderStation-v0": "waveglider.tasks:WaveGliderStationEnv",
    "WaveGlider-v2": "waveglider.tasks:WaveGliderTransitEnv",
    "WaveGliderWings-v2": "waveglider.tasks:WaveGliderTransitEnv",
    "WaveGliderWaypoint-v1": "waveglider.tasks:WaveGliderWaypointEnv",
    "WaveGliderStation-v1": "waveglider.tasks:WaveGliderStationEnv",
    "WaveGliderTethered-v0": "waveglider.tasks:WaveGliderTetheredTransitEnv",
    "WaveGliderTetheredWaypoint-v0": "waveglider.tasks:WaveGliderTetheredWaypointEnv",
    "WaveGliderTetheredStation-v0": "waveglider.tasks:WaveGliderTetheredStationEnv",
}
"""The single-env class of every id."""

ENV_IDS = tuple(_core.env_ids())
"""Every registered id, in the core's order."""


def register_envs() -> None:
    """Registers every id (idempotent), with the Rust batch as its vector entry point.

    The spec's ``max_episode_steps`` is the id's default episode length (the core's),
    applied by Gymnasium's ``TimeLimit``; a single env truncates only when given a length
    itself, so ``gym.make(id, max_episode_steps=N)`` is honoured for any N, in every
    vectorisation mode. The vector env receives N (or the default) from ``gym.make_vec``."""
    import gymnasium

    missing = set(ENV_IDS) ^ set(ENTRY_POINTS)
    if missing:
        raise RuntimeError(f"ids without an entry point (or without a task): {sorted(missing)}")
    for env_id in ENV_IDS:
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point=ENTRY_POINTS[env_id],
            vector_entry_point="waveglider.vector:WaveGliderVectorEnv",
            max_episode_steps=int(_core.spec(env_id)["max_episode_steps"]),
            kwargs={"env_id": env_id},
        )
