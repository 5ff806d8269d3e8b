"""The tethered glider's case studies (``waveglider cases --case tethered``).

The vehicle is :class:`waveglider.TetheredSimulator`: a surface float towed by a winged
sub on an elastic umbilical (docs/model.md §9). Each run starts at rest in its calm-water
equilibrium in a JONSWAP sea, settles for ``settle_s`` and measures the float's mean speed
through the water (its horizontal distance over the rest of the run, with no current) and
the umbilical's tension. The study sweeps the sea state (H_s at the nominal T_p, T_p at the
nominal H_s), the umbilical's length, the wings' stop angle and their spring, each point over
``seeds`` sea draws, and writes one table (``tethered.csv``), one figure (``tethered.png``)
and the summary.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from waveglider._core import TetheredSimulator
from waveglider.cases import T_975

TETHERED = "tethered"
#: The published band of through-water speed for H_s 1–2 m (m/s), and where it comes from.
PUBLISHED_BAND_M_S = (0.3, 0.8)
PUBLISHED_SOURCE = (
    "deployed SV2/SV3 gliders make about 0.4–0.7 m/s through the water, rising weakly "
    "with the sea state (Manley & Willcox 2010; Thomson et al. 2018; the PacX crossing "
    "averaged about 0.6 m/s over ground); the band widens it by 0.1 m/s each way"
)


@dataclass(frozen=True)
class TetheredStudy:
    """The sweeps: each a parameter and its values, the others at the nominal point."""

    hs_m: tuple[float, ...] = (0.5, 1.0, 1.5, 2.0, 3.0)
    tp_s: tuple[float, ...] = (5.0, 7.0, 9.0, 11.0)
    tether_m: tuple[float, ...] = (3.0, 5.0, 7.0, 9.0, 11.0)
    limit_deg: tuple[float, ...] = (10.0, 15.0, 20.0, 30.0, 40.0)
    spring_n_m_rad: tuple[float, ...] = (1.0, 5.0, 20.0, 50.0)
    nominal_hs_m: float = 1.5
    nominal_tp_s: float = 7.0
    seeds: tuple[int, ...] = (0, 1, 2, 3, 4, 5)
    duration_s: float = 300.0
    settle_s: float = 60.0
    dt: float = 0.01
    preset: str = "sv2"
    direction_deg: float = 0.0
    params: Mapping[str, float] = field(default_factory=dict)
    #: Where the physics reads the water (:class:`waveglider.TetheredSimulator`'s ``water``):
    #: ``"points"`` (every point, the committed table) or ``"local"`` (about 6.5× faster).
    water: str = "points"


TETHERED_STUDY = TetheredStudy()


@dataclass(frozen=True)
class Run:
    """One run: its sweep, the swept value, the sea and the parameters over the preset."""

    sweep: str
    value: float
    hs_m: float
    tp_s: float
    seed: int
    params: Mapping[str, float]


def runs(study: TetheredStudy = TETHERED_STUDY) -> list[Run]:
    """Every run of the study, sweep by sweep."""
    hs, tp = study.nominal_hs_m, study.nominal_tp_s
    base = dict(study.params)
    out: list[Run] = []

    def add(sweep: str, values: Iterable[float], make: Callable[[float], tuple]) -> None:
        for v in values:
            h, t, extra = make(v)
            for seed in study.seeds:
                out.append(Run(sweep, float(v), h, t, seed, {**base, **extra}))

    add("hs_m", study.hs_m, lambda v: (v, tp, {}))
    add("tp_s", study.tp_s, lambda v: (hs, v, {}))
    add("tether_m", study.tether_m, lambda v: (hs, tp, {"tether.length_m": v}))
    add("limit_deg", study.limit_deg, lambda v: (hs, tp, {"wing.limit_rad": math.radians(v)}))
    add("spring_n_m_rad", study.spring_n_m_rad, lambda v: (hs, tp, {"wing.spring_n_m_rad": v}))
    return out


def sea_config(hs_m: float, tp_s: float, seed: int, direction_deg: float = 0.0) -> dict:
    """A JONSWAP sea of H_s and T_p, its phases drawn from ``seed``."""
    return {
        "sea": {
            "kind": "jonswap",
            "significant_height_m": hs_m,
            "peak_period_s": tp_s,
            "seed": seed,
            "direction_deg": direction_deg,
        }
    }


def simulate(run: Run, study: TetheredStudy = TETHERED_STUDY) -> dict[str, float]:
    """One run: the mean speed through the water after ``settle_s`` (m/s), the tension's
    mean, least and greatest (N), the wings' largest angle (deg)."""
    sim = TetheredSimulator(
        params=dict(run.params),
        preset=study.preset,
        sea=sea_config(run.hs_m, run.tp_s, run.seed, study.direction_deg),
        dt=study.dt,
        water=study.water,
    )
    per = max(1, round(0.1 / study.dt))
    settle = round(study.settle_s / study.dt / per)
    total = round(study.duration_s / study.dt / per)
    sim.step(settle * per)
    start, t0 = sim.float_position(), sim.time
    tensions, wings = [], 0.0
    for _ in range(total - settle):
        sim.step(per)
        tensions.append(sim.tension())
        wings = max(wings, float(np.max(np.abs(sim.wing_angles()))))
    moved = sim.float_position() - start
    tension = np.asarray(tensions)
    return {
        "speed_m_s": float(np.hypot(moved[0], moved[1]) / (sim.time - t0)),
        "tension_mean_n": float(tension.mean()),
        "tension_min_n": float(tension.min()),
        "tension_max_n": float(tension.max()),
        "wing_max_deg": math.degrees(wings),
    }


def run_study(
    study: TetheredStudy = TETHERED_STUDY,
    workers: int = 2,
    progress: Callable[[int, int], None] | None = None,
) -> list[dict[str, Any]]:
    """Every run (in ``workers`` threads: each releases the GIL while it steps), one row
    each."""
    todo = runs(study)
    rows: list[dict[str, Any]] = []
    with ThreadPoolExecutor(max_workers=workers) as pool:
        for k, (run, result) in enumerate(
            zip(todo, pool.map(lambda r: simulate(r, study), todo), strict=True)
        ):
            rows.append(
                {
                    "sweep": run.sweep,
                    "value": run.value,
                    "hs_m": run.hs_m,
                    "tp_s": run.tp_s,
                    "seed": run.seed,
                    **result,
                }
            )
            if progress is not None:
                progress(k + 1, len(todo))
    return rows


def summarize(rows: Sequence[Mapping[str, Any]], study: TetheredStudy = TETHERED_STUDY) -> dict:
    """Per sweep and value: the mean speed over the seeds with its 95 % interval (t), the
    tension's least; and whether the published band holds at H_s 1–2 m."""
    out: dict[str, Any] = {}
    for sweep in ("hs_m", "tp_s", "tether_m", "limit_deg", "spring_n_m_rad"):
        entries = []
        values = sorted({r["value"] for r in rows if r["sweep"] == sweep})
        for v in values:
            group = [r for r in rows if r["sweep"] == sweep and r["value"] == v]
            speeds = np.array([r["speed_m_s"] for r in group])
            half = _half_width(speeds)
            entries.append(
                {
                    "value": v,
                    "speed_m_s": float(speeds.mean()),
                    "half_width_m_s": half,
                    "tension_min_n": float(min(r["tension_min_n"] for r in group)),
                    "tension_max_n": float(max(r["tension_max_n"] for r in group)),
                    "wing_max_deg": float(max(r["wing_max_deg"] for r in group)),
                }
            )
        out[sweep] = entries
    in_band = [e for e in out["hs_m"] if 1.0 <= e["value"] <= 2.0]
    lo, hi = PUBLISHED_BAND_M_S
    out["published_band"] = {
        "band_m_s": [lo, hi],
        "holds": all(lo <= e["speed_m_s"] <= hi for e in in_band),
        "source": PUBLISHED_SOURCE,
    }
    out["meta"] = {
        "preset": study.preset,
        "seeds": list(study.seeds),
        "duration_s": study.duration_s,
        "settle_s": study.settle_s,
        "dt": study.dt,
        "water": study.water,
        "nominal": {"hs_m": study.nominal_hs_m, "tp_s": study.nominal_tp_s},
    }
    return out


def _half_width(x: np.ndarray) -> float:
    """The Student-t 95 % half-width of the mean of ``x`` (0 for one value)."""
    if len(x) < 2:
        return 0.0
    return float(T_975.get(len(x), 1.96) * x.std(ddof=1) / math.sqrt(len(x)))


def write_table(rows: Sequence[Mapping[str, Any]], path: Path) -> None:
    """One CSV row per run."""
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


SWEEP_LABELS = {
    "hs_m": "significant wave height H_s (m)",
    "tp_s": "peak period T_p (s)",
    "tether_m": "umbilical length (m)",
    "limit_deg": "wing stop angle (deg)",
    "spring_n_m_rad": "wing spring (N m/rad)",
}


def figure(summary: Mapping[str, Any]):
    """Speed through the water against each swept parameter, the published band shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 5, figsize=(17, 3.6), sharey=True)
    lo, hi = summary["published_band"]["band_m_s"]
    for ax, (sweep, label) in zip(axes, SWEEP_LABELS.items(), strict=True):
        entries = summary[sweep]
        x = [e["value"] for e in entries]
        y = [e["speed_m_s"] for e in entries]
        err = [e["half_width_m_s"] for e in entries]
        if sweep == "hs_m":
            # The band is published for H_s 1–2 m; the other sweeps are at H_s 1.5 m.
            ax.fill_between([1.0, 2.0], lo, hi, color="0.88", label="published band")
        else:
            ax.axhspan(lo, hi, color="0.88", label="published band")
        ax.errorbar(x, y, yerr=err, marker="o", capsize=3)
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("speed through water (m/s)")
    axes[0].legend(loc="upper left", fontsize=8)
    fig.suptitle(
        "Tethered glider (SV2-like preset), JONSWAP seas; mean and 95 % interval over seeds"
    )
    fig.tight_layout()
    return fig


def markdown(summary: Mapping[str, Any]) -> str:
    """The summary as Markdown tables, one per sweep."""
    lines = []
    for sweep, label in SWEEP_LABELS.items():
        lines += [
            f"| {label} | speed (m/s, 95 %) | tension min–max (N) | wings max (deg) |",
            "|---|---|---|---|",
        ]
        for e in summary[sweep]:
            lines.append(
                f"| {e['value']:g} | {e['speed_m_s']:.3f} ± {e['half_width_m_s']:.3f} | "
                f"{e['tension_min_n']:.0f}–{e['tension_max_n']:.0f} | {e['wing_max_deg']:.1f} |"
            )
        lines.append("")
    return "\n".join(lines)
