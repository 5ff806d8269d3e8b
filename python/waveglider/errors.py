"""Exception classes raised by waveglider.

Every error the package raises on purpose is a :class:`WaveGliderError`. Errors caused by the
caller's input are also :class:`ValueError` s, so ``except ValueError`` keeps working.
"""

from __future__ import annotations


class WaveGliderError(Exception):
    """Base class of every waveglider error."""


class ConfigError(WaveGliderError, ValueError):
    """A configuration that cannot be used: unknown key, wrong type, value out of range.

    The message names the field by its dotted path, e.g. ``wing.chord_m``.
    """


class InvalidInputError(WaveGliderError, ValueError):
    """A call argument that cannot be used (non-finite value, out of range, wrong shape)."""


class DivergedError(WaveGliderError, RuntimeError):
    """The integration produced a non-finite state; the simulator keeps its last finite state."""


class InternalError(WaveGliderError, RuntimeError):
    """A bug: the Rust core panicked. The panic was caught at the boundary; discard the object
    that raised it and please report the message."""


class ResetNeededError(WaveGliderError, RuntimeError):
    """An environment stepped before its first reset, after its episode ended, or closed."""


__all__ = [
    "ConfigError",
    "DivergedError",
    "InvalidInputError",
    "ResetNeededError",
    "WaveGliderError",
]
