"""Exception classes raised by waveglider.

The classes are created once by the compiled core and raised there by type; this module
re-exports them. Every error the package raises on purpose is a :class:`WaveGliderError`.
Errors caused by the caller's input are also :class:`ValueError` s, so ``except ValueError``
keeps working; :class:`OutOfMemoryError` is also a :class:`MemoryError`.

- :class:`ConfigError` (``ValueError``): a configuration field unknown, of the wrong type or
  out of range, or a physics step beyond the configuration's stability bound.
- :class:`UnknownArgumentError` (``ConfigError`` and ``TypeError``): a keyword argument an
  environment does not take (``gym.make(id, frameskip=4)``), worded as Python words an
  unexpected keyword argument.
- :class:`InvalidInputError` (``ValueError``): a call argument that cannot be used.
- :class:`DivergedError` (``RuntimeError``): a physics step turned non-finite or left the
  physical envelope (``waveglider.ENVELOPE``); the simulator keeps its last physical state.
- :class:`ResetNeededError` (``RuntimeError``): an env stepped before ``reset``, after its
  episode ended or after ``close``.
- :class:`OutOfMemoryError` (``MemoryError``): a batch or record too large; the message
  gives the size asked for.
- :class:`ConcurrentUseError` (``RuntimeError``): one object used from two threads at once.
- :class:`InternalError` (``RuntimeError``): the Rust core panicked (a bug; please report).
"""

from __future__ import annotations

from waveglider._core import (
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

__all__ = [
    "ConcurrentUseError",
    "ConfigError",
    "DivergedError",
    "InternalError",
    "InvalidInputError",
    "OutOfMemoryError",
    "ResetNeededError",
    "UnknownArgumentError",
    "WaveGliderError",
]
