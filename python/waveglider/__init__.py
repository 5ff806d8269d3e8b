"""waveglider: the WAVE wave glider as a simulator and a reinforcement-learning environment.

The physics (an 8-DoF hull-and-wings model in a regular wave or an irregular, directional sea
with a current) is Rust; this package is the Python front door.

>>> import waveglider
>>> sim = waveglider.Simulator()          # the calibrated default preset
>>> log = sim.run(2.0)                     # dict of numpy arrays
>>> float(log["t"][-1])
2.0
"""

from __future__ import annotations

from waveglider import _core
from waveglider._core import (
    BYTES_PER_ENV,
    DEFAULT_DT,
    ENVELOPE,
    MAX_ENVS,
    MAX_SAMPLES,
    MAX_STEPS_PER_CALL,
    Simulator,
    TetheredSimulator,
    __version__,
    config_ranges,
    hydrostatics,
    preset_names,
)
from waveglider._core import resolve_config as _resolve_config
from waveglider.errors import (
    ConcurrentUseError,
    ConfigError,
    DivergedError,
    InternalError,
    InvalidInputError,
    OutOfMemoryError,
    ResetNeededError,
    UnknownArgumentError,
    WaveGliderError,
)
from waveglider.registration import register_envs
from waveglider.sea import Sea


def __getattr__(name: str):
    # The environment classes import gymnasium; load them on first use.
    if name == "WaveGliderEnv":
        from waveglider.env import WaveGliderEnv

        return WaveGliderEnv
    if name == "WaveGliderVectorEnv":
        from waveglider.vector import WaveGliderVectorEnv

        return WaveGliderVectorEnv
    if name in (
        "WaveGliderTransitEnv",
        "WaveGliderWaypointEnv",
        "WaveGliderStationEnv",
        "WaveGliderTetheredTransitEnv",
        "WaveGliderTetheredWaypointEnv",
        "WaveGliderTetheredStationEnv",
    ):
        from waveglider import tasks

        return getattr(tasks, name)
    raise AttributeError(f"module 'waveglider' has no attribute {name!r}")


register_envs()


def spec(env_id: str) -> dict:
    """Everything about a registered id, from the Rust core that owns it: the observation
    layout (name, unit, low, high, noise of each entry), the actions (name, description, the
    physical range [-1, 1] maps onto, unit), the reward terms (which sum to the reward), the
    info keys, the termination names, the reset options, the main metric, the arguments with
    their defaults, the control period and the episode length."""
    return _core.spec(env_id)


def resolve_config(config=None) -> dict:
    """The effective, validated parameters for a ``config`` argument (preset, path or dict)."""
    return _resolve_config(config)


__all__ = [
    "BYTES_PER_ENV",
    "DEFAULT_DT",
    "ENVELOPE",
    "MAX_ENVS",
    "MAX_SAMPLES",
    "MAX_STEPS_PER_CALL",
    "ConcurrentUseError",
    "ConfigError",
    "DivergedError",
    "InternalError",
    "InvalidInputError",
    "OutOfMemoryError",
    "ResetNeededError",
    "Sea",
    "Simulator",
    "TetheredSimulator",
    "UnknownArgumentError",
    "WaveGliderEnv",
    "WaveGliderError",
    "WaveGliderStationEnv",
    "WaveGliderTetheredStationEnv",
    "WaveGliderTetheredTransitEnv",
    "WaveGliderTetheredWaypointEnv",
    "WaveGliderTransitEnv",
    "WaveGliderVectorEnv",
    "WaveGliderWaypointEnv",
    "__version__",
    "config_ranges",
    "hydrostatics",
    "preset_names",
    "resolve_config",
    "spec",
]
