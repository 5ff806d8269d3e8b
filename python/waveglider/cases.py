"""The paper's case studies: the nominal run (Fig. 6) and four parameter sweeps (Figs. 7-10),
and two studies beyond the paper: speed against sea state in irregular JONSWAP head seas, and
the physics options beyond the paper (docs/model.md §7.1) on the paper's cases.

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
import csv
import itertools
import json
import sys
import textwrap
from collections.abc import Iterable, Mapping, Sequence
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

OPTIONS = "options"

OPTION_SETS: dict[str, Overrides] = {
    "none": {},
    "froude_krylov": {"hull": {"froude_krylov": True}},
    "wing_added_mass": {"wing": {"added_mass_factor": 1.0}},
    "wheeler": {"sea": {"stretching": "wheeler"}},
    "all": {
        "hull": {"froude_krylov": True},
        "wing": {"added_mass_factor": 1.0},
        "sea": {"stretching": "wheeler"},
    },
}
"""The physics options beyond the paper (docs/model.md §2.3, §3.4, §4.3), each alone and all
together; ``none`` is the base config unchanged (the old physics, bit for bit)."""


@dataclass(frozen=True)
class OptionsStudy:
    """Every option set of :data:`OPTION_SETS` on the paper's cases (the nominal run and the
    four sweeps) and on one JONSWAP head sea over seeds: mean v_x of every run, and for the
    nominal run wing 1's mean |lift| and the wing's and the hull's pitch amplitudes."""

    sea_height_m: float = 0.6
    sea_period_s: float = 3.0
    seeds: tuple[int, ...] = (0, 1, 2, 3)

    @staticmethod
    def runs_of_a_set() -> dict[str, Overrides]:
        """Run name (``nominal``, ``joint_limit_deg_45``, ``jonswap_seed0``) → override."""
        out: dict[str, Overrides] = {NOMINAL: {}}
        for case, sweep in SWEEPS.items():
            for value in sweep.values:
                out[f"{case}_{sweep.key(value)}"] = sweep.override(value)
        return out

    def sea_runs(self) -> dict[str, Overrides]:
        """Run name (``jonswap_seed0``) → override of the JONSWAP sea's runs."""
        return {
            f"jonswap_seed{seed}": SeaStateStudy.override(
                self.sea_height_m, self.sea_period_s, seed
            )
            for seed in self.seeds
        }

    def runs(self) -> dict[str, Overrides]:
        """Value key (``<option set>:<run name>``, e.g. ``wheeler:joint_limit_deg_45``) →
        config override: the option set's override with the run's merged over it."""
        per_set = {**self.runs_of_a_set(), **self.sea_runs()}
        return {
            options_key(name, run): deep_merge(options, override)
            for name, options in OPTION_SETS.items()
            for run, override in per_set.items()
        }


OPTIONS_STUDY = OptionsStudy()

CASE_NAMES: tuple[str, ...] = (NOMINAL, *SWEEPS, SEA_STATE)
"""The cases ``all`` stands for: the paper's and the sea-state study."""
EXTRA_CASE_NAMES: tuple[str, ...] = (OPTIONS,)
"""Cases run only when named (``all`` keeps the paper's outputs): the options study."""
KNOWN_CASE_NAMES: tuple[str, ...] = (*CASE_NAMES, *EXTRA_CASE_NAMES)


def options_key(option_set: str, run: str) -> str:
    """The value key of one run of the options study."""
    return f"{option_set}:{run}"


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
    """The requested case names in registry order; ``"all"`` stands for every case of
    :data:`CASE_NAMES` (not the extra cases, which run only when named)."""
    requested = set(names)
    unknown = requested - {*KNOWN_CASE_NAMES, "all"}
    if unknown:
        raise ValueError(
            f"unknown case(s) {', '.join(sorted(unknown))}; choose from "
            f"{', '.join(KNOWN_CASE_NAMES)} or all"
        )
    return [
        name
        for name in KNOWN_CASE_NAMES
        if name in requested or ("all" in requested and name in CASE_NAMES)
    ]


def case_overrides(name: str) -> dict[str, Overrides]:
    """Value key → config override for each run of case ``name``."""
    if name not in KNOWN_CASE_NAMES:
        raise ValueError(f"unknown case {name!r}; choose from {', '.join(KNOWN_CASE_NAMES)}")
    if name == NOMINAL:
        return {NOMINAL: {}}
    if name == SEA_STATE:
        return SEA_STATE_STUDY.runs()
    if name == OPTIONS:
        return OPTIONS_STUDY.runs()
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
        if case == OPTIONS:
            # One table for the study, no log per run; keep only what its metrics read.
            results[case][key] = {name: log[name] for name in OPTIONS_LOG_COLUMNS}
            continue
        write_csv(log, out / "csv" / f"{run_name(case, key)}.csv")
        results[case][key] = log
    write_figures(results, out)
    summary = summarize(results, run_metadata(duration, dt, sample_every, base_config))
    if OPTIONS in summary:
        write_options_table(summary[OPTIONS], table_path(out, OPTIONS))
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    return summary


def clear_outputs(out_dir: str | Path) -> None:
    """Removes what an earlier run wrote into ``out_dir`` (the CSV logs, tables, figures and
    summary of every case), so that a new run never mixes with an old one; other files stay."""
    out = Path(out_dir)
    for case in CASE_NAMES:
        figure_path(out, case).unlink(missing_ok=True)
        for key in case_overrides(case):
            (out / "csv" / f"{run_name(case, key)}.csv").unlink(missing_ok=True)
    for case in EXTRA_CASE_NAMES:
        figure_path(out, case).unlink(missing_ok=True)
        table_path(out, case).unlink(missing_ok=True)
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


def amplitude_deg(log: Log, name: str, window: float = WING_ANGLE_WINDOW_S) -> float:
    """Half the peak-to-peak of angle ``name`` (rad in the log) over the last ``window`` s, in
    degrees (the wing's amplitude for ``q1``, the hull's pitch amplitude for ``pitch``)."""
    values = log[name][log["t"] >= _window_start(log, window)]
    return float(np.degrees(0.5 * (np.max(values) - np.min(values))))


def paper_findings(nominal_vx: float, sweeps: Mapping[str, Sequence[float]]) -> int:
    """How many of the paper's 11 findings (docs/model.md §7) the mean v_x of the nominal run
    and of the sweeps (case → mean v_x in the order of the sweep's values) meet; the test of
    finding 4 is the paper's (L = 45° drifts downwave, v > 0)."""
    lim, area, freq, amp = (list(sweeps[case]) for case in SWEEPS)
    return sum(
        [
            -0.20 <= nominal_vx <= -0.05,
            lim[0] < 0.0,
            lim[1] < 0.0,
            lim[2] > 0.0,
            lim[3] > 0.0,
            area[1] < area[0],
            area[1] - area[2] < area[0] - area[1],
            freq[0] > min(freq[1:3]),
            freq[3] > min(freq[1:3]),
            amp[0] > min(amp[1:3]),
            amp[3] > min(amp[1:3]),
        ]
    )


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
        elif case == OPTIONS:
            summary[case] = options_summary(logs)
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


OPTIONS_LOG_COLUMNS = ("t", "x", "pitch", "q1", "lift1", "lift2")
"""The log columns the options study's metrics read."""


def options_summary(logs: Mapping[str, Log], study: OptionsStudy = OPTIONS_STUDY) -> dict:
    """Per option set: its override, the nominal run's mean v_x, wing 1's mean |lift| (N) and
    the wing's and the hull's pitch amplitudes (°, last 6 s), each sweep's mean v_x, the
    JONSWAP sea's mean v_x over the seeds (95 % interval, each seed's) and the findings met."""
    sets = {}
    for name, options in OPTION_SETS.items():

        def vx(run: str, name: str = name) -> float:
            return mean_vx(logs[options_key(name, run)])

        nominal = logs[options_key(name, NOMINAL)]
        sweeps = {
            case: {sweep.key(v): vx(f"{case}_{sweep.key(v)}") for v in sweep.values}
            for case, sweep in SWEEPS.items()
        }
        seeds = {seed: vx(f"jonswap_seed{seed}") for seed in study.seeds}
        sets[name] = {
            "overrides": options,
            "nominal": {
                "mean_vx": mean_vx(nominal),
                "mean_abs_lift1_n": mean_abs_lift(nominal)[0],
                "wing_amplitude_deg": amplitude_deg(nominal, "q1"),
                "pitch_amplitude_deg": amplitude_deg(nominal, "pitch"),
            },
            **sweeps,
            "jonswap": {**mean_with_interval(seeds.values()), "seeds": seeds},
            "findings": paper_findings(
                mean_vx(nominal), {case: list(v.values()) for case, v in sweeps.items()}
            ),
        }
    return {
        "jonswap_sea": {
            "significant_height_m": study.sea_height_m,
            "peak_period_s": study.sea_period_s,
            "seeds": list(study.seeds),
        },
        "angle_window_s": WING_ANGLE_WINDOW_S,
        "findings_of": 11,
        "sets": sets,
    }


def options_table(entry: Mapping[str, Any]) -> tuple[list[str], list[list[Any]]]:
    """The options study's table: a header and one row per option set (numbers unrounded)."""
    header = ["options", "nominal_mean_vx"]
    first = next(iter(entry["sets"].values()))
    for case in SWEEPS:
        header += [f"{case}_{key}_mean_vx" for key in first[case]]
    header += ["jonswap_mean_vx", *(f"jonswap_seed{s}_mean_vx" for s in first["jonswap"]["seeds"])]
    header += [
        "nominal_mean_abs_lift1_n",
        "nominal_wing_amplitude_deg",
        "nominal_pitch_amplitude_deg",
        "findings",
    ]
    rows = []
    for name, row in entry["sets"].items():
        nominal = row["nominal"]
        values: list[Any] = [name, nominal["mean_vx"]]
        for case in SWEEPS:
            values += list(row[case].values())
        values += [row["jonswap"]["mean_vx"], *row["jonswap"]["seeds"].values()]
        values += [
            nominal["mean_abs_lift1_n"],
            nominal["wing_amplitude_deg"],
            nominal["pitch_amplitude_deg"],
            row["findings"],
        ]
        rows.append(values)
    return header, rows


def write_options_table(entry: Mapping[str, Any], path: Path) -> None:
    """Writes the options study's table as CSV (floats to 9 significant digits)."""
    header, rows = options_table(entry)
    with path.open("w", newline="", encoding="utf-8") as file:
        writer = csv.writer(file)
        writer.writerow(header)
        for row in rows:
            writer.writerow([CSV_FORMAT % v if isinstance(v, float) else v for v in row])


def options_markdown(entry: Mapping[str, Any]) -> str:
    """The options study's table in Markdown, rounded as docs/model.md §7.1 shows it."""
    sea = entry["jonswap_sea"]
    seeds = sea["seeds"]
    header = (
        "| options | nominal v_x | L = 20/30/45/60° v_x | S ×1/2/4 v_x | ω = 1.5/2/2.5/3 v_x "
        "| A = 0.15/0.20/0.25/0.30 v_x "
        f"| JONSWAP H_s {sea['significant_height_m']:g} m T_p {sea['peak_period_s']:g} s v_x "
        f"(seeds {seeds[0]}–{seeds[-1]}) | nominal mean \\|lift\\| (N) "
        "| nominal wing amplitude (°) | nominal pitch amplitude (°) | findings |"
    )
    lines = [header, "|" + "---|" * 11]

    def joined(values: Iterable[float]) -> str:
        return " / ".join(f"{v:+.3f}" for v in values)

    for name, row in entry["sets"].items():
        nominal = row["nominal"]
        sweeps = " | ".join(joined(row[case].values()) for case in SWEEPS)
        sea_vx = row["jonswap"]
        lines.append(
            f"| {name} | {nominal['mean_vx']:+.3f} | {sweeps} "
            f"| {sea_vx['mean_vx']:+.3f} ({joined(sea_vx['seeds'].values())}) "
            f"| {nominal['mean_abs_lift1_n']:.1f} | {nominal['wing_amplitude_deg']:.1f} "
            f"| {nominal['pitch_amplitude_deg']:.1f} | {row['findings']}/{entry['findings_of']} |"
        )
    return "\n".join(lines)


def options_figure(logs: Mapping[str, Log], study: OptionsStudy = OPTIONS_STUDY) -> Figure:
    """Per option set: mean v_x (nominal and the JONSWAP sea with its seeds and 95 % interval),
    mean v_x against the joint limit, wing 1's mean |lift| and the wing's amplitude."""
    entry = options_summary(logs, study)
    sets = entry["sets"]
    names = list(sets)
    at = np.arange(len(names))
    figure = Figure(figsize=(11, 7), layout="constrained")
    (ax_vx, ax_lim), (ax_lift, ax_amp) = figure.subplots(2, 2)
    width = 0.38
    nominal_vx = [sets[n]["nominal"]["mean_vx"] for n in names]
    ax_vx.bar(at - width / 2, nominal_vx, width, label="nominal (regular sea)")
    sea_means = np.array([sets[n]["jonswap"]["mean_vx"] for n in names])
    low = sea_means - np.array([sets[n]["jonswap"]["ci95"][0] for n in names])
    high = np.array([sets[n]["jonswap"]["ci95"][1] for n in names]) - sea_means
    sea = entry["jonswap_sea"]
    ax_vx.bar(
        at + width / 2,
        sea_means,
        width,
        yerr=[low, high],
        capsize=3,
        label=f"JONSWAP $H_s$ {sea['significant_height_m']:g} m, "
        f"$T_p$ {sea['peak_period_s']:g} s (95 % CI)",
    )
    for i, n in enumerate(names):
        seeds = list(sets[n]["jonswap"]["seeds"].values())
        ax_vx.plot([i + width / 2] * len(seeds), seeds, ".", color="0.3")
    ax_vx.set(
        ylabel="mean $v_x$ (m/s)",
        title=f"(a) Mean $v_x$, last {MEAN_VX_WINDOW_S:g} s (negative = countercurrent)",
    )
    low_end, high_end = ax_vx.get_ylim()
    ax_vx.set_ylim(low_end, high_end + 0.35 * (high_end - low_end))  # room for the legend
    ax_vx.legend(fontsize="small", loc="upper center", ncols=2)
    sweep = SWEEPS["joint_limit_deg"]
    for (n, row), style in zip(sets.items(), itertools.cycle(("o-", "s--", "^:")), strict=False):
        ax_lim.plot(sweep.values, list(row["joint_limit_deg"].values()), style, label=n)
    ax_lim.set(xlabel=sweep.axis_label, ylabel="mean $v_x$ (m/s)", title="(b) Mean $v_x$ against L")
    ax_lim.set_xticks(sweep.values)
    ax_lim.legend(fontsize="small")
    lift = [sets[n]["nominal"]["mean_abs_lift1_n"] for n in names]
    ax_lift.bar(at, lift, color="tab:green")
    ax_lift.set(
        ylabel="mean |lift| (N)",
        title=f"(c) Nominal: wing 1 mean |lift|, last {MEAN_VX_WINDOW_S:g} s",
    )
    amplitude = [sets[n]["nominal"]["wing_amplitude_deg"] for n in names]
    ax_amp.bar(at, amplitude, color="tab:purple")
    ax_amp.set(
        ylabel="amplitude (deg)",
        title=f"(d) Nominal: wing 1 amplitude, last {WING_ANGLE_WINDOW_S:g} s",
    )
    for ax in (ax_vx, ax_lift, ax_amp):
        labels = [
            f"{textwrap.fill(n.replace('_', ' '), 10)}\n{sets[n]['findings']}/{entry['findings_of']}"
            for n in names
        ]
        ax.set_xticks(at, labels, fontsize="small")
    for ax in (ax_vx, ax_lim, ax_lift, ax_amp):
        ax.axhline(0.0, color="k", linewidth=0.8)
        ax.grid(True, alpha=0.4)
    figure.suptitle("Physics options beyond the paper (labels: option set, paper findings met)")
    return figure


def table_path(out_dir: str | Path, case: str) -> Path:
    """Where the table of an extra case is written."""
    return Path(out_dir) / f"{case}.csv"


def write_csv(log: Log, path: Path) -> None:
    """Writes a log as CSV: a header of the log keys, one row per sample."""
    columns = np.column_stack([np.asarray(column, dtype=float) for column in log.values()])
    np.savetxt(path, columns, fmt=CSV_FORMAT, delimiter=",", header=",".join(log), comments="")


def figure_path(out_dir: str | Path, case: str) -> Path:
    """Where the figure of ``case`` is written."""
    return Path(out_dir) / f"{case}.png"


def write_figures(results: Mapping[str, Mapping[str, Log]], out_dir: str | Path) -> None:
    """One PNG per case: the Fig. 6-style panels for nominal, a Figs. 7-10-style page per sweep,
    the sea-state and the options studies' panels."""
    for case, logs in results.items():
        if case == NOMINAL:
            figure = nominal_figure(logs[NOMINAL])
        elif case == SEA_STATE:
            figure = sea_state_figure(logs)
        elif case == OPTIONS:
            figure = options_figure(logs)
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
