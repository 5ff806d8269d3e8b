"""The sea on its own: surface height and water velocity anywhere, for plots and checks.

The same sea the simulator sails in: built by the Rust core from the ``[sea]`` and
``[current]`` tables of a config, sampled there (the GIL released), broadcast here.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from waveglider import _core

__all__ = ["Sea"]


class Sea:
    """A sea (regular, JONSWAP or Pierson–Moskowitz, optionally short-crested) and a current.

    Args:
        config: the same forms as :class:`waveglider.Simulator` (``None`` for the default
            preset, a preset name, a TOML path, or a dict of overrides such as
            ``{"sea": {"kind": "jonswap", "significant_height_m": 0.8}}``); only the
            ``[sea]`` and ``[current]`` tables are used.

    Raises:
        waveglider.ConfigError: a bad sea or current field, named.

    Conventions: NED axes (x north, y east, z down), SI units. ``elevation`` is the surface's
    z (the simulator's sign: a crest is negative). ``velocity`` is the inertial water velocity
    (orbital plus current), shape ``(..., 3)``; above the mean level (z < 0) the orbital
    velocity keeps its z = 0 attenuation. The same config gives the same sea, bit for bit.

    >>> sea = Sea({"sea": {"kind": "jonswap", "seed": 1}})
    >>> sea.elevation([0.0, 1.0], 0.0, 0.0).shape
    (2,)
    """

    def __init__(self, config: Any = None) -> None:
        self._core = _core.Sea(config)

    @classmethod
    def _from_core(cls, core: _core.Sea) -> Sea:
        sea = cls.__new__(cls)
        sea._core = core
        return sea

    @staticmethod
    def _flat(*arrays: Any) -> tuple[tuple[int, ...], list[np.ndarray]]:
        broadcast = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in arrays))
        shape = broadcast[0].shape
        return shape, [np.ascontiguousarray(a).ravel() for a in broadcast]

    def elevation(self, x: Any, y: Any, t: Any) -> np.ndarray | float:
        """Surface height h (m, NED: negative above the mean level) at (x, y) (m) and time
        t (s); the arguments broadcast like numpy arrays. A float for scalar arguments."""
        shape, flat = self._flat(x, y, t)
        out = self._core.elevation(*flat).reshape(shape)
        return float(out) if out.ndim == 0 else out

    def velocity(self, x: Any, y: Any, z: Any, t: Any) -> np.ndarray:
        """Water velocity (m/s, inertial NED, current included) at (x, y, z) (m) and time t
        (s), shape ``broadcast_shape + (3,)``."""
        shape, flat = self._flat(x, y, z, t)
        return self._core.velocity(*flat).reshape((*shape, 3))

    @property
    def components(self) -> dict[str, np.ndarray]:
        """The wave components of a spectral sea as arrays of equal length: ``frequency``
        (rad/s), ``wavenumber`` (rad/m), ``direction`` (rad, clockwise from +x, the direction
        of travel), ``amplitude`` (m) and ``phase`` (rad). Empty for a regular sea."""
        return self._core.components

    @property
    def config(self) -> dict[str, Any]:
        """``{"sea": {...}, "current": {...}}``: every parameter of this sea."""
        return self._core.config

    @property
    def kind(self) -> str:
        """``"regular"``, ``"jonswap"`` or ``"pierson_moskowitz"``."""
        return self._core.kind

    @property
    def current(self) -> tuple[float, float, float]:
        """The current's velocity (m/s, inertial NED)."""
        return self._core.current

    @property
    def significant_height(self) -> float:
        """4 √m₀ of the components (m): the significant height the sea carries (for a regular
        wave, 4 · A/√2)."""
        c = self.components
        if len(c["amplitude"]):
            return float(4.0 * np.sqrt(0.5 * np.sum(c["amplitude"] ** 2)))
        return float(4.0 * self.config["sea"]["amplitude_m"] / np.sqrt(2.0))

    def __reduce__(self):
        return (Sea, (self.config,))

    def __repr__(self) -> str:
        s = self.config["sea"]
        if self.kind == "regular":
            waves = f"regular A={s['amplitude_m']} m ω={s['frequency_rad_s']} rad/s"
        else:
            waves = (
                f"{self.kind} Hs={s['significant_height_m']} m Tp={s['peak_period_s']} s "
                f"N={s['components']} spreading={s['spreading_s']} seed={s['seed']}"
            )
        c = self.config["current"]
        return (
            f"Sea({waves}, direction={s['direction_deg']}°, current={c['speed_m_s']} m/s "
            f"toward {c['direction_deg']}°)"
        )
