"""The paper's case studies: the nominal run (Fig. 6) and four parameter sweeps (Figs. 7-10),
and a study beyond the paper: speed against sea state in irregular JONSWAP head seas.

A case maps *value keys* (the strings used in ``summary.json``: ``"20"``, ``"2.0"``, ``"0.20"``)
to config overrides. Each override is deep-merged onto a base config (``None``, a preset name,
a TOML path or a dict of overrides), so a sweep changes one field and keeps every other setting
of the base, including the user's other overrides in the same section. The nominal run is the
base config unchanged; the presets' defaults are the paper's nominal values (joint limit 20°,
wing area ×1, ω = 2.5 rad/s, k = 0.6 rad/m, A = 0.25 m). Every run starts from a fresh
:class:`~waveglider.Simulator`, i.e. from the paper's initial state.

>>> logs = run_case("wing_area_factor", duration=1.0)
>>> sorted(logs)
['1', '2', '4']
"""

from __future__ import annotations

import copy
import itertools
import json
import sys
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from tqdm import tqdm

import waveglider

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

Log = dict[str, np.ndarray]
Overrides = dict[str, Any]
BaseConfig = str | Path | Mapping[str, Any] | None

NOMINAL = "nominal"
MEAN_VX_WINDOW_S = 20.0
WING_ANGLE_WINDOW_S = 6.0
FIGURE_DPI = 120
CSV_FORMAT = "%.9g"
LINE_STYLES = ("-", "--", ":")


@dataclass(frozen=True)
class Sweep:
    """One parameter sweep: the config field it varies and the values the paper tries."""

    section: str
    field: str
    values: tuple[float, ...]
    key_format: str
    axis_label: str
    title: str

    def key(self, value: float) -> str:
        """The value as it is keyed in ``summary.json`` and named in CSV files."""
        return self.key_format.format(value)

    def override(self, value: float) -> Overrides:
        """The config override that sets the swept field to ``value``."""
        return {self.section: {self.field: value}}


SWEEPS: dict[str, Sweep] = {
    "joint_limit_deg": Sweep(
        "joint", "limit_deg", (20.0, 30.0, 45.0, 60.0), "{:.0f}", "joint limit (deg)", "Joint limit"
    ),
    "wing_area_factor": Sweep(
        "wing", "area_factor", (1.0, 2.0, 4.0), "{:.0f}", "wing area factor (× S)", "Wing area"
    ),
    "wave_frequency_rad_s": Sweep(
        "sea",
        "frequency_rad_s",
        (1.5, 2.0, 2.5, 3.0),
        "{:.1f}",
        "wave frequency ω (rad/s)",
        "Wave frequency",
    ),
    "wave_amplitude_m": Sweep(
        "sea",
        "amplitude_m",
        (0.15, 0.20, 0.25, 0.30),
        "{:.2f}",
        "wave amplitude A (m)",
        "Wave amplitude",
    ),
}
SEA_STATE = "sea_state"


@dataclass(frozen=True)
class SeaStateStudy:
    """Mean speed against H_s (at a fixed T_p) and against T_p (at a fixed H_s) in JONSWAP
    head seas (waves toward +x, the glider starting toward −x, long-crested), over seeds."""

    heights_m: tuple[float, ...] = (0.3, 0.5, 0.7, 0.9)
    height_period_s: float = 3.0
    periods_s: tuple[float, ...] = (2.0, 2.5, 3.0, 3.5, 4.5)
    period_height_m: float = 0.6
    seeds: tuple[int, ...] = (0, 1, 2, 3)

    def runs(self) -> dict[str, Overrides]:
        """Value key (``hs_0.30_seed0``, ``tp_2.5_seed1``) → config override."""
        out: dict[str, Overrides] = {}
        for seed in self.seeds:
            for hs in self.heights_m:
                out[f"hs_{hs:.2f}_seed{seed}"] = self.override(hs, self.height_period_s, seed)
            for tp in self.periods_s:
                out[f"tp_{tp:.1f}_seed{seed}"] = self.override(self.period_height_m, tp, seed)
        return out

    @staticmethod
    def override(hs: float, tp: float, seed: int) -> Overrides:
        """The sea of one run."""
        return {
            "sea": {
                "kind": "jonswap",
                "significant_height_m": hs,
                "peak_period_s": tp,
                "seed": seed,
            }
        }


SEA_STATE_STUDY = SeaStateStudy()
T_975 = {2: 12.706, 3: 4.303, 4: 3.182, 5: 2.776, 6: 2.571, 8: 2.365, 10: 2.262}

CASE_NAMES: tuple[str, ...] = (NOMINAL, *SWEEPS, SEA_STATE)


# --- configuration ------------------------------------------------------------------------------


def deep_merge(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """A new dict: ``base`` with ``override`` merged in, nested dicts merged key by key."""
    merged = copy.deepcopy(dict(base))
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def load_base_config(config: BaseConfig) -> Overrides:
    """The base config as a dict of overrides (a preset becomes ``{"preset": name}``).

    Raises :class:`~waveglider.ConfigError` for a TOML file that is missing or malformed.
    """
    if config is None:
        return {}
    if isinstance(config, Mapping):
        return copy.deepcopy(dict(config))
    if isinstance(config, str) and config in waveglider.preset_names():
        return {"preset": config}
    return _load_toml(Path(config))


def _load_toml(path: Path) -> Overrides:
    try:
        with path.open("rb") as file:
            return tomllib.load(file)
    except OSError as err:
        presets = ", ".join(waveglider.preset_names())
        raise waveglider.ConfigError(
            f"cannot read config {str(path)!r} ({err.strerror}); expected a preset ({presets}) "
            "or a TOML file"
        ) from err
    except tomllib.TOMLDecodeError as err:
        raise waveglider.ConfigError(f"invalid TOML in {path}: {err}") from err


def describe_config(config: BaseConfig) -> str:
    """A short human-readable description of a base config, for the summary's metadata."""
    if config is None:
        return "preset default"
    if isinstance(config, Mapping):
        return "overrides " + json.dumps(config, sort_keys=True)
    if isinstance(config, str) and config in waveglider.preset_names():
        return f"preset {config}"
    return f"file {config}"


# --- the registry -------------------------------------------------------------------------------


def select_cases(names: Iterable[str]) -> list[str]:
    """The requested case names in registry order; ``"all"`` stands for every case."""
    requested = set(names)
    unknown = requested - {*CASE_NAMES, "all"}
    if unknown:
        raise ValueError(
            f"unknown case(s) {', '.join(sorted(unknown))}; choose from "
            f"{', '.join(CASE_NAMES)} or all"
        )
    return [name for name in CASE_NAMES if "all" in requested or name in requested]


def case_overrides(name: str) -> dict[str, Overrides]:
    """Value key → config override for each run of case ``name``."""
    if name not in CASE_NAMES:
        raise ValueError(f"unknown case {name!r}; choose from {', '.join(CASE_NAMES)}")
    if name == NOMINAL:
        return {NOMINAL: {}}
    if name == SEA_STATE:
        return SEA_STATE_STUDY.runs()
    sweep = SWEEPS[name]
    return {sweep.key(value): sweep.override(value) for value in sweep.values}


def case_configs(name: str, base_config: BaseConfig = None) -> dict[str, Overrides]:
    """Value key → full config (base deep-merged with the run's override) for case ``name``."""
    base = load_base_config(base_config)
    return {key: deep_merge(base, override) for key, override in case_overrides(name).items()}


def run_name(case: str, key: str) -> str:
    """The file stem of one run: ``nominal`` or ``<case>_<value>``."""
    return case if case == NOMINAL else f"{case}_{key}"


# --- running ------------------------------------------------------------------------------------


def _simulator(config: Overrides, dt: float | None) -> waveglider.Simulator:
    return waveglider.Simulator(config, dt=waveglider.DEFAULT_DT if dt is None else dt)


def run_case(
    name: str,
    duration: float = 30.0,
    base_config: BaseConfig = None,
    dt: float | None = None,
    sample_every: float = 0.01,
) -> dict[str, Log]:
    """Runs every value of case ``name`` from the paper's initial state; value key → log."""
    return {
        key: _simulator(config, dt).run(duration, sample_every=sample_every)
        for key, config in case_configs(name, base_config).items()
    }


def run_cases(
    names: Iterable[str],
    duration: float = 30.0,
    out_dir: str | Path = "cases-out",
    base_config: BaseConfig = None,
    progress: bool = True,
    dt: float | None = None,
    sample_every: float = 0.01,
) -> dict[str, Any]:
    """Runs the cases, writes ``csv/*.csv``, the figures and ``summary.json``; returns the summary.

    Every config is validated before the first run starts, so a bad config fails fast.
    """
    cases = select_cases(names)
    runs = [
        (case, key, _simulator(config, dt))
        for case in cases
        for key, config in case_configs(case, base_config).items()
    ]
    out = Path(out_dir)
    (out / "csv").mkdir(parents=True, exist_ok=True)
    clear_outputs(out)
    results: dict[str, dict[str, Log]] = {case: {} for case in cases}
    for case, key, sim in tqdm(runs, desc="case studies", unit="run", disable=not progress):
        log = sim.run(duration, sample_every=sample_every)
        write_csv(log, out / "csv" / f"{run_name(case, key)}.csv")
        results[case][key] = log
    write_figures(results, out)
    summary = summarize(results, run_metadata(duration, dt, sample_every, base_config))
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    return summary


def clear_outputs(out_dir: str | Path) -> None:
    """Removes what an earlier run wrote into ``out_dir`` (the CSV logs, figures and summary
    of every case), so that a new run never mixes with an old one; other files stay."""
    out = Path(out_dir)
    for case in CASE_NAMES:
        figure_path(out, case).unlink(missing_ok=True)
        for key in case_overrides(case):
            (out / "csv" / f"{run_name(case, key)}.csv").unlink(missing_ok=True)
    (out / "summary.json").unlink(missing_ok=True)


def run_metadata(
    duration: float, dt: float | None, sample_every: float, base_config: BaseConfig
) -> dict[str, Any]:
    """The ``meta`` entry of ``summary.json``: run settings, base config and package version."""
    return {
        "duration_s": duration,
        "dt_s": waveglider.DEFAULT_DT if dt is None else dt,
        "sample_every_s": sample_every,
        "mean_vx_window_s": MEAN_VX_WINDOW_S,
        "config": describe_config(base_config),
        "version": waveglider.__version__,
    }


# --- metrics ------------------------------------------------------------------------------------


def _window_start(log: Log, window: float) -> float:
    if window <= 0:
        raise ValueError(f"window must be positive, got {window}")
    t = log["t"]
    return max(float(t[-1]) - window, float(t[0]))


def mean_vx(log: Log, window: float = MEAN_VX_WINDOW_S) -> float:
    """Mean inertial x velocity (m/s) over the last ``window`` s, from the displacement.

    Uses the whole run when it is shorter than ``window``. Negative means countercurrent.
    """
    t, x = log["t"], log["x"]
    start = _window_start(log, window)
    span = float(t[-1]) - start
    if span <= 0:
        raise ValueError("mean_vx needs a log that spans a positive time")
    return float((x[-1] - np.interp(start, t, x)) / span)


def mean_abs_lift(log: Log, window: float = MEAN_VX_WINDOW_S) -> tuple[float, float]:
    """Mean |lift| (N) of wing 1 and wing 2 over the last ``window`` s (or the whole run)."""
    in_window = log["t"] >= _window_start(log, window)
    wing1, wing2 = (float(np.mean(np.abs(log[k][in_window]))) for k in ("lift1", "lift2"))
    return wing1, wing2


def distance_m(log: Log) -> float:
    """Net x displacement over the run (m): x_end − x_start."""
    return float(log["x"][-1] - log["x"][0])


def summarize(results: Mapping[str, Mapping[str, Log]], meta: Mapping[str, Any]) -> dict[str, Any]:
    """The ``summary.json`` content: mean_vx per sweep value, mean_vx and distance for nominal."""
    summary: dict[str, Any] = {}
    for case, logs in results.items():
        if case == NOMINAL:
            log = logs[NOMINAL]
            summary[case] = {"mean_vx": mean_vx(log), "distance_m": distance_m(log)}
        elif case == SEA_STATE:
            summary[case] = sea_state_summary(logs)
        else:
            summary[case] = {key: mean_vx(log) for key, log in logs.items()}
    summary["meta"] = dict(meta)
    return summary


# --- output -------------------------------------------------------------------------------------


def mean_with_interval(values: Iterable[float]) -> dict[str, Any]:
    """Mean and Student-t 95 % interval of the mean (the interval is the mean alone for one
    value)."""
    v = np.asarray(list(values), dtype=float)
    mean = float(np.mean(v))
    if len(v) < 2:
        return {"mean_vx": mean, "ci95": [mean, mean], "n": len(v)}
    t = T_975.get(len(v), 1.96)
    half = t * float(np.std(v, ddof=1)) / np.sqrt(len(v))
    return {"mean_vx": mean, "ci95": [mean - half, mean + half], "n": len(v)}


def sea_state_summary(logs: Mapping[str, Log], study: SeaStateStudy = SEA_STATE_STUDY) -> dict:
    """Per H_s and per T_p: mean_vx over the seeds with its 95 % interval, and each seed's."""

    def group(prefix: str, values: Iterable[float], fmt: str) -> dict[str, Any]:
        out = {}
        for value in values:
            key = fmt.format(value)
            runs = {s: mean_vx(logs[f"{prefix}_{key}_seed{s}"]) for s in study.seeds}
            out[key] = {**mean_with_interval(runs.values()), "seeds": runs}
        return out

    return {
        "spectrum": "jonswap, gamma 3.3, 32 components, long-crested head seas",
        "hs_m": group("hs", study.heights_m, "{:.2f}"),
        "hs_at_tp_s": study.height_period_s,
        "tp_s": group("tp", study.periods_s, "{:.1f}"),
        "tp_at_hs_m": study.period_height_m,
    }


def sea_state_figure(logs: Mapping[str, Log], study: SeaStateStudy = SEA_STATE_STUDY) -> Figure:
    """Mean v_x against H_s and against T_p: every seed, the mean and its 95 % interval."""
    summary = sea_state_summary(logs, study)
    figure = Figure(figsize=(12, 4.8), layout="constrained")
    axes = figure.subplots(1, 2, sharey=True)
    panels = (
        (
            axes[0],
            "hs_m",
            study.heights_m,
            "significant height $H_s$ (m)",
            f"against $H_s$ at $T_p$ = {study.height_period_s:g} s",
        ),
        (
            axes[1],
            "tp_s",
            study.periods_s,
            "peak period $T_p$ (s)",
            f"against $T_p$ at $H_s$ = {study.period_height_m:g} m",
        ),
    )
    for ax, key, values, label, title in panels:
        entries = list(summary[key].values())
        means = np.array([e["mean_vx"] for e in entries])
        low = means - np.array([e["ci95"][0] for e in entries])
        high = np.array([e["ci95"][1] for e in entries]) - means
        for e, v in zip(entries, values, strict=True):
            ax.plot([v] * len(e["seeds"]), list(e["seeds"].values()), ".", color="0.6")
        ax.errorbar(values, means, yerr=[low, high], fmt="o-", capsize=4, label="mean, 95 % CI")
        ax.axhline(0.0, color="k", linewidth=0.8)
        ax.set(xlabel=label, title=title)
        ax.grid(True, alpha=0.4)
        ax.legend(fontsize="small")
    axes[0].set_ylabel(f"mean $v_x$, last {MEAN_VX_WINDOW_S:g} s (m/s; negative = countercurrent)")
    figure.suptitle("Irregular head seas (JONSWAP γ = 3.3, 32 components; grey: single seeds)")
    return figure


def write_csv(log: Log, path: Path) -> None:
    """Writes a log as CSV: a header of the log keys, one row per sample."""
    columns = np.column_stack([np.asarray(column, dtype=float) for column in log.values()])
    np.savetxt(path, columns, fmt=CSV_FORMAT, delimiter=",", header=",".join(log), comments="")


def figure_path(out_dir: str | Path, case: str) -> Path:
    """Where the figure of ``case`` is written."""
    return Path(out_dir) / f"{case}.png"


def write_figures(results: Mapping[str, Mapping[str, Log]], out_dir: str | Path) -> None:
    """One PNG per case: the Fig. 6-style panels for nominal, a Figs. 7-10-style page per sweep."""
    for case, logs in results.items():
        if case == NOMINAL:
            figure = nominal_figure(logs[NOMINAL])
        elif case == SEA_STATE:
            figure = sea_state_figure(logs)
        else:
            figure = sweep_figure(case, logs)
        figure.savefig(figure_path(out_dir, case), dpi=FIGURE_DPI)


def _plot_lines(
    ax: Axes, t: np.ndarray, series: Mapping[str, np.ndarray], ylabel: str, title: str
) -> None:
    # Dashes keep a series visible when it overlays the previous one (the two wings often do).
    for (label, values), style in zip(series.items(), itertools.cycle(LINE_STYLES)):
        ax.plot(t, values, style, label=label, linewidth=1.0)
    ax.set(ylabel=ylabel, title=title)
    ax.grid(True, alpha=0.4)
    ax.legend(loc="upper right", fontsize="small")


def _degrees(log: Log, *names: str) -> dict[str, np.ndarray]:
    return {name: np.degrees(log[name]) for name in names}


def _plot_wing_angles(ax: Axes, log: Log) -> None:
    limit = np.degrees(log["limit1"])
    ax.plot(log["t"], limit, "k--", linewidth=0.8, label="± joint limit")
    ax.plot(log["t"], -limit, "k--", linewidth=0.8)
    _plot_lines(ax, log["t"], _degrees(log, "q1", "q2"), "wing angle (deg)", "(b) Wing angles")


def nominal_figure(log: Log) -> Figure:
    """The nominal run in the spirit of the paper's Fig. 6, as eight panels (a)-(e)."""
    t = log["t"]
    figure = Figure(figsize=(13, 13), layout="constrained")
    axes = figure.subplots(4, 2, sharex=True)
    xyz = {name: log[name] for name in ("x", "y", "z")}
    _plot_lines(axes[0, 0], t, xyz, "position (m)", "(a) Hull position (NED)")
    rpy = _degrees(log, "roll", "pitch")
    rpy["yaw − 180°"] = np.degrees(np.unwrap(log["yaw"])) - 180.0
    _plot_lines(axes[0, 1], t, rpy, "angle (deg)", "(a) Hull attitude")
    _plot_wing_angles(axes[1, 0], log)
    rates = _degrees(log, "dq1", "dq2")
    _plot_lines(axes[1, 1], t, rates, "joint rate (deg/s)", "(c) Wing joint rates")
    velocity = {name: log[name] for name in ("vx", "vy", "vz")}
    _plot_lines(axes[2, 0], t, velocity, "velocity (m/s)", "(c) Hull velocity (inertial NED)")
    waves = {"wave height (surface z above hull)": log["wave_height"], "hull depth": log["depth"]}
    _plot_lines(axes[2, 1], t, waves, "NED z offset (m)", "(d) Wave height and hull depth")
    lift = {"wing 1": log["lift1"], "wing 2": log["lift2"]}
    _plot_lines(axes[3, 0], t, lift, "lift (N)", "(e) Wing lift")
    aoa = {"wing 1": np.degrees(log["aoa1"]), "wing 2": np.degrees(log["aoa2"])}
    _plot_lines(axes[3, 1], t, aoa, "angle of attack (deg)", "(e) Wing angle of attack")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    figure.suptitle(
        f"Nominal case: mean $v_x$ = {mean_vx(log):+.3f} m/s, distance = {distance_m(log):+.2f} m"
    )
    return figure


def _plot_sweep_series(ax_x: Axes, ax_q1: Axes, sweep: Sweep, logs: Mapping[str, Log]) -> None:
    for key, log in logs.items():
        ax_x.plot(log["t"], log["x"], label=key, linewidth=1.2)
        recent = log["t"] >= _window_start(log, WING_ANGLE_WINDOW_S)
        ax_q1.plot(log["t"][recent], np.degrees(log["q1"][recent]), label=key, linewidth=1.2)
    ax_x.set(ylabel="x (m)", title="Hull x position (heading 180°, forward = −x)")
    ax_q1.set(ylabel="q1 (deg)", title=f"Wing 1 angle, last {WING_ANGLE_WINDOW_S:g} s")
    for ax in (ax_x, ax_q1):
        ax.set_xlabel("time (s)")
        ax.legend(title=sweep.axis_label, fontsize="small")


def _plot_sweep_metrics(ax_vx: Axes, ax_lift: Axes, sweep: Sweep, logs: Mapping[str, Log]) -> None:
    values = list(sweep.values)
    ax_vx.plot(values, [mean_vx(log) for log in logs.values()], "o-")
    ax_vx.axhline(0.0, color="k", linewidth=0.8)
    window = f"last {MEAN_VX_WINDOW_S:g} s"
    ax_vx.set(ylabel="mean $v_x$ (m/s)", title=f"Mean $v_x$, {window} (negative = countercurrent)")
    lifts = np.array([mean_abs_lift(log) for log in logs.values()])
    ax_lift.plot(values, lifts[:, 0], "o-", label="wing 1")
    ax_lift.plot(values, lifts[:, 1], "s--", label="wing 2")
    ax_lift.set(ylabel="mean |lift| (N)", title=f"Mean |lift|, {window}")
    ax_lift.legend(fontsize="small")
    for ax in (ax_vx, ax_lift):
        ax.set_xlabel(sweep.axis_label)
        ax.set_xticks(values)


def sweep_figure(case: str, logs: Mapping[str, Log]) -> Figure:
    """A sweep in the spirit of the paper's Figs. 7-10: x(t), mean v_x, q1(t), mean |lift|."""
    sweep = SWEEPS[case]
    ordered = {sweep.key(value): logs[sweep.key(value)] for value in sweep.values}
    figure = Figure(figsize=(13, 8.5), layout="constrained")
    (ax_x, ax_vx), (ax_q1, ax_lift) = figure.subplots(2, 2)
    _plot_sweep_series(ax_x, ax_q1, sweep, ordered)
    _plot_sweep_metrics(ax_vx, ax_lift, sweep, ordered)
    for ax in (ax_x, ax_q1, ax_vx, ax_lift):
        ax.grid(True, alpha=0.4)
    figure.suptitle(f"{sweep.title} sweep ({case})")
    return figure
