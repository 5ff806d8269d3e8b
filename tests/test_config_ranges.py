"""Every config field is range-checked where it is declared: each numeric key of
resolve_config() has a range exported by the core, and NaN, ±inf and values just beyond the
range are ConfigErrors naming that field."""

from __future__ import annotations

import copy
import math
import re

import pytest

import waveglider
from waveglider import ConfigError

RANGES = waveglider.config_ranges()


def numeric_leaves(table: dict, prefix: str = "") -> list[str]:
    out = []
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out += numeric_leaves(value, f"{name}.")
        elif isinstance(value, list):
            out += [f"{name}[{i}]" for i, v in enumerate(value) if isinstance(v, int | float)]
        elif isinstance(value, int | float) and not isinstance(value, bool):
            out.append(name)
    return out


def test_every_numeric_key_of_every_preset_has_a_range():
    for preset in waveglider.preset_names():
        missing = set(numeric_leaves(waveglider.resolve_config(preset))) - set(RANGES)
        assert not missing, f"{preset}: no range for {sorted(missing)}"
    assert len(RANGES) > 60


def bad_values(r: dict) -> list[float]:
    step = 1 if r["integer"] else max(abs(r["high"] - r["low"]), 1.0) * 1e-3
    below = r["low"] - step if r["low_inclusive"] else r["low"]
    values = [below, r["high"] + step]
    return values if r["integer"] else [*values, math.nan, math.inf, -math.inf]


def override(base: dict, name: str, value: float) -> dict:
    match = re.fullmatch(r"(\w+)\.(\w+)(?:\[(\d+)\])?", name)
    section, key, index = match.groups()
    config = copy.deepcopy(base)
    if index is None:
        config.setdefault(section, {})[key] = value
    else:
        array = list(waveglider.resolve_config("paper-literal")[section][key])
        array[int(index)] = value
        config.setdefault(section, {})[key] = array
    return config


@pytest.mark.parametrize("name", sorted(RANGES))
def test_nan_infinities_and_out_of_range_values_name_the_field(name):
    r = RANGES[name]
    field = name.split("[")[0]
    for value in bad_values(r):
        if r["integer"] and math.isfinite(value) and abs(value) < 2**63:
            value = int(value)
        elif r["integer"]:
            value = 2**63
        with pytest.raises(ConfigError, match=re.escape(field)):
            waveglider.resolve_config(override({"preset": "paper-literal"}, name, value))
