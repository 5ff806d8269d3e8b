"""Gymnasium registration of ``WaveGlider-v0`` and ``WaveGliderWings-v0``."""

from __future__ import annotations

ENV_IDS = ("WaveGlider-v0", "WaveGliderWings-v0")


def register_envs() -> None:
    """Registers both ids (idempotent), with the Rust batch as their vector entry point."""
    import gymnasium

    kwargs = {"WaveGlider-v0": {}, "WaveGliderWings-v0": {"propeller": False}}
    for env_id in ENV_IDS:
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point="waveglider.env:WaveGliderEnv",
            vector_entry_point="waveglider.vector:WaveGliderVectorEnv",
            max_episode_steps=240,
            kwargs=kwargs[env_id],
        )
