"""docs/model.md's parameter tables against the core's field table: every row's default is
the `default` preset's value and every plain range is the range the checker applies
(``waveglider._core.config_ranges()``), so the page cannot drift from the code."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from waveglider import _core

MODEL = Path(__file__).resolve().parents[1] / "docs" / "model.md"
ROW = re.compile(r"^\| .*\| `([a-z_]+\.[a-z_0-9]+)` \|")

# Ranges written as a rule rather than an interval (checked by the rule's own tests).
RULES = {
    "hull.reserve_buoyancy_kg",  # the derived hull mass must be > 0
    "hull.centre_of_gravity_m",  # within the hull's semi-axes
    "joint.limit_deg",  # up to limit_max_deg
}


def rows() -> list[tuple[str, str, str]]:
    out = []
    for line in MODEL.read_text().splitlines():
        m = ROW.match(line)
        if m:
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            out.append((m.group(1), cells[3], cells[4]))
    return out


SUPERSCRIPT = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")


def number(text: str) -> float:
    """A number as the page writes it: −, thin spaces, 10⁶, 2⁶³ − 1."""
    t = text.replace("−", "-").replace(" ", "").strip()
    m = re.fullmatch(r"(-?)10([⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+)", t)
    if m:
        return float(m.group(1) + "1") * 10.0 ** int(m.group(2).translate(SUPERSCRIPT))
    m = re.fullmatch(r"2([⁰¹²³⁴⁵⁶⁷⁸⁹]+)-1", t)
    if m:
        return 2.0 ** int(m.group(1).translate(SUPERSCRIPT)) - 1
    return float(t)


def default_value(cell: str):
    """The leading default of a cell: a number, an array or a quoted name; None if absent."""
    cell = cell.strip()
    if cell.startswith("absent"):
        return None
    m = re.match(r'`"([a-z_]+)"`', cell)
    if m:
        return m.group(1)
    m = re.match(r"\[([^\]]*)\]", cell)
    if m:
        return [number(x) for x in m.group(1).split(",")]
    m = re.match(r"[−\-]?[0-9][0-9.]*", cell)
    assert m, f"unreadable default {cell!r}"
    return number(m.group(0))


def plain_range(cell: str) -> tuple[float, float, bool] | None:
    """The interval of a range cell (after ``each`` for arrays, or after the names it also
    takes: ``"none"` or [1, 1000]``), or None for a name list or no range."""
    m = re.match(r'(?:each |`"[a-z_]+"` or )?([\[(])([^,\]]+), ([^\]]+)\]', cell.strip())
    if not m:
        return None
    return number(m.group(2)), number(m.group(3)), m.group(1) == "["


def test_the_tables_cover_every_section():
    keys = {k for k, _, _ in rows()}
    assert len(keys) >= 40
    assert {k.split(".")[0] for k in keys} >= {"sea", "hull", "wing", "joint", "propeller"}


@pytest.mark.parametrize(("key", "default", "range_cell"), rows(), ids=lambda v: str(v)[:40])
def test_each_row_states_the_defaults_and_ranges_of_the_code(key, default, range_cell):
    config = _core.resolve_config("default")
    section, field = key.split(".")
    actual = config[section].get(field)
    expected = default_value(default)
    if isinstance(expected, list):
        assert actual == pytest.approx(expected, rel=1e-12, abs=1e-12), key
    elif isinstance(expected, float):
        assert isinstance(actual, int | float) and math.isclose(actual, expected), (key, actual)
    else:
        assert actual == expected, (key, actual)
    if key in RULES:
        return
    stated = plain_range(range_cell)
    ranges = _core.config_ranges()
    code = ranges.get(key) or ranges.get(f"{key}[0]")
    if stated is None:
        assert code is None, f"{key}: the code checks {code}, the page says {range_cell!r}"
        return
    assert code is not None, f"{key}: the page states {range_cell!r}, the code checks none"
    low, high, low_inclusive = stated
    assert math.isclose(code["low"], low, abs_tol=1e-12), (key, code)
    assert math.isclose(code["high"], high, rel_tol=1e-12), (key, code)
    assert code["low_inclusive"] == low_inclusive, (key, code)
