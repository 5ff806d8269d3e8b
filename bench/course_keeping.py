"""Course keeping, measured: heading hold with the rudder, turning, passive stability with
fins, and what the rudder costs.

    python bench/course_keeping.py [--out DIR] [--quick]

Writes ``DIR/course_keeping.json`` (every number printed) and ``DIR/course_keeping.png``
(heading against time without a rudder, with fins of several sizes; the turning circle),
and prints the tables of docs/simulator.md's "Course keeping" section. Headings are relative to
the waves: 0° is head seas (the glider heading into the waves), 180° following seas. The
controller is the built-in PD heading hold (``Simulator.heading_hold``) at 10 Hz.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

import waveglider

CONTROL_PERIOD_S = 0.1
SETTLE_S = 20.0
START_OFF_DEG = 20.0
HEADINGS_DEG = (0.0, 45.0, 90.0, 135.0, 180.0)
# The nominal regular sea's energy (A = 0.25 m, ω = 2.5 rad/s) as a JONSWAP sea.
JONSWAP = {
    "kind": "jonswap",
    "significant_height_m": 4 * 0.25 / math.sqrt(2),
    "peak_period_s": 2 * math.pi / 2.5,
    "seed": 1,
}
FIN_AREAS_M2 = (0.0, 0.01, 0.04, 0.09, 0.16)
RESPONSE_OFFSETS_DEG = (5.0, 10.0, 20.0, 45.0)


def wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def target_for(relative_deg: float) -> float:
    """The compass heading (rad) at `relative_deg` to waves travelling toward +x."""
    return wrap(math.pi - math.radians(relative_deg))


def sail(config, heading0: float, duration: float, target: float | None, limits=None):
    """Runs `duration` s from heading `heading0`; with a `target`, the PD holds it. Returns
    (t, yaw, x, y, rudder) sampled at the control period."""
    sim = waveglider.Simulator(config)
    sim.reset(rpy=(0.0, 0.0, heading0))
    steps = round(CONTROL_PERIOD_S / sim.dt)
    limits = tuple(sim.state["command_limits"]) if limits is None else limits
    rows = []
    for k in range(round(duration / CONTROL_PERIOD_S)):
        rudder = 0.0 if target is None else sim.heading_hold(target)
        sim.step(steps, limits=limits, rudder=rudder if target is not None else None)
        p = sim.state["position"]
        rows.append(((k + 1) * CONTROL_PERIOD_S, sim.rpy[2], p[0], p[1], sim.state["rudder"]))
    return np.array(rows).T


def hold(sea: dict | None, relative_deg: float, duration: float) -> dict:
    config = {"preset": "stabilised", **({"sea": sea} if sea else {})}
    target = target_for(relative_deg)
    t, yaw, x, y, rudder = sail(config, target + math.radians(START_OFF_DEG), duration, target)
    late = t > SETTLE_S
    error = np.degrees([wrap(v - target) for v in yaw[late]])
    i0 = np.argmax(late)
    along = (x[-1] - x[i0]) * math.cos(target) + (y[-1] - y[i0]) * math.sin(target)
    return {
        "rms_error_deg": float(np.sqrt(np.mean(error**2))),
        "mean_error_deg": float(np.mean(error)),
        "mean_abs_rudder_deg": float(np.degrees(np.mean(np.abs(rudder[late])))),
        "speed_made_good_m_s": float(along / (t[-1] - t[i0])),
    }


def turning(duration: float) -> dict:
    """Full rudder to starboard from head seas: diameter of the circle, time to turn 90° and
    180° (the nominal sea under the wings alone; calm water at full thrust)."""
    out = {}
    for name, sea, thrust in (
        ("regular", None, 0.0),
        ("calm, 2 N thrust", {"amplitude_m": 0.0}, 2.0),
    ):
        config = {"preset": "stabilised", **({"sea": sea} if sea else {})}
        sim = waveglider.Simulator(config)
        full = math.radians(waveglider.resolve_config("stabilised")["rudder"]["max_deg"])
        sim.reset(rpy=(0.0, 0.0, math.pi))
        steps = round(CONTROL_PERIOD_S / sim.dt)
        track, turned, times = [], 0.0, {}
        previous = sim.rpy[2]
        for k in range(round(duration / CONTROL_PERIOD_S)):
            sim.step(steps, thrust=thrust, rudder=full)
            yaw = sim.rpy[2]
            turned += wrap(yaw - previous)
            previous = yaw
            p = sim.state["position"]
            track.append((p[0], p[1]))
            for angle in (90, 180, 360):
                if turned >= math.radians(angle) and angle not in times:
                    times[angle] = (k + 1) * CONTROL_PERIOD_S
        track = np.array(track)
        # The extent of the first full turn's track (the waves also carry the glider along).
        first = track[: round(times[360] / CONTROL_PERIOD_S)] if 360 in times else track
        span = np.ptp(first, axis=0)
        out[name] = {
            "time_to_90_s": times.get(90),
            "time_to_180_s": times.get(180),
            "time_to_360_s": times.get(360),
            "diameter_m": float(max(span)) if 360 in times else None,
            "track": track[:: max(1, len(track) // 400)].tolist(),
        }
    return out


def fin_response(duration: float) -> dict:
    """Heading against time with fixed symmetric 20° stops and no rudder, started off head
    seas, without and with fins."""
    out = {}
    for area in FIN_AREAS_M2:
        side = math.sqrt(area)
        config = {"fin": {"enabled": area > 0, "chord_m": side or 0.1, "span_m": side or 0.1}}
        runs = {}
        for off in RESPONSE_OFFSETS_DEG:
            t, yaw, *_ = sail(config, math.pi + math.radians(off), duration, None)
            off_head = np.unwrap([wrap(v - math.pi) for v in yaw])
            runs[f"{off:g}"] = np.degrees(off_head).tolist()
        out[f"{area:g}"] = {"t": t.tolist(), "heading_off_head_seas_deg": runs}
    return out


def costs(duration: float) -> dict:
    """Head-sea speed with the rudder fitted at 0 against none; steering by unequal stops."""

    def speed(config, limits=None) -> tuple[float, float]:
        t, yaw, x, _, _ = sail(config, math.pi, duration, None, limits)
        late = t > SETTLE_S
        i0 = np.argmax(late)
        rate = float(np.degrees(np.mean(np.diff(np.unwrap(yaw[late]))) / CONTROL_PERIOD_S))
        return float(-(x[-1] - x[i0]) / (t[-1] - t[i0])), rate

    bare, _ = speed("default")
    fitted, _ = speed({"preset": "stabilised"})
    unequal = {}
    for l1, l2 in ((20, 20), (15, 30), (30, 15), (10, 40)):
        v, r = speed({"preset": "stabilised"}, (math.radians(l1), math.radians(l2)))
        unequal[f"{l1}/{l2}"] = {"upwave_speed_m_s": v, "mean_yaw_rate_deg_s": r}
    return {
        "head_sea_speed_without_rudder_m_s": bare,
        "head_sea_speed_with_rudder_at_0_m_s": fitted,
        "unequal_stops_with_rudder_at_0": unequal,
    }


def figure(result: dict, path: Path) -> None:
    from matplotlib.figure import Figure

    fins = result["fin_response"]
    fig = Figure(figsize=(14, 8), layout="constrained")
    axes = fig.subplots(2, 3)
    for ax, (area, run) in zip(axes.flat, fins.items(), strict=False):
        for off, heading in run["heading_off_head_seas_deg"].items():
            ax.plot(run["t"], heading, label=f"{off}° off")
        ax.set(
            title="no fin" if float(area) == 0 else f"fin {float(area):g} m²",
            xlabel="time (s)",
            ylabel="heading − head seas (deg)",
        )
        ax.axhline(0, color="k", lw=0.6)
        ax.grid(alpha=0.4)
        ax.legend(fontsize="small")
    ax = axes.flat[-1]
    for name, turn in result["turning"].items():
        track = np.array(turn["track"])
        ax.plot(track[:, 1], track[:, 0], label=name)
    ax.set(title="full rudder from head seas (track)", xlabel="y east (m)", ylabel="x north (m)")
    ax.set_aspect("equal")
    ax.grid(alpha=0.4)
    ax.legend(fontsize="small")
    fig.suptitle("Course keeping: no rudder (fixed 20° stops) with fins; turning circle")
    fig.savefig(path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("course-out"))
    parser.add_argument("--quick", action="store_true", help="shorter runs (a smoke test)")
    args = parser.parse_args(argv)
    hold_s, turn_s, response_s = (30.0, 60.0, 20.0) if args.quick else (80.0, 240.0, 120.0)
    result = {
        "hold": {
            sea_name: {f"{h:g}": hold(sea, h, hold_s) for h in HEADINGS_DEG}
            for sea_name, sea in (("regular", None), ("jonswap", JONSWAP))
        },
        "turning": turning(turn_s),
        "fin_response": fin_response(response_s),
        "costs": costs(60.0 if not args.quick else 30.0),
        "gains": "built-in HeadingHold (Simulator.heading_hold)",
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "course_keeping.json").write_text(json.dumps(result, indent=1) + "\n")
    figure(result, args.out / "course_keeping.png")
    print("heading hold (RMS error after 20 s, deg / speed made good along the heading, m/s):")
    for sea_name, rows in result["hold"].items():
        cells = [
            f"{h}°: {r['rms_error_deg']:.1f} / {r['speed_made_good_m_s']:+.3f}"
            for h, r in rows.items()
        ]
        print(f"  {sea_name:8s} " + "   ".join(cells))
    for name, turn in result["turning"].items():
        print(
            f"turning ({name}): 90° in {turn['time_to_90_s']} s, 180° in "
            f"{turn['time_to_180_s']} s, diameter {turn['diameter_m']} m"
        )
    c = result["costs"]
    print(
        f"head-sea speed: {c['head_sea_speed_without_rudder_m_s']:.3f} m/s without rudder, "
        f"{c['head_sea_speed_with_rudder_at_0_m_s']:.3f} m/s with it at 0"
    )
    for stops, r in c["unequal_stops_with_rudder_at_0"].items():
        print(
            f"  stops {stops}°: upwave {r['upwave_speed_m_s']:+.3f} m/s, yaw rate "
            f"{r['mean_yaw_rate_deg_s']:+.2f} °/s"
        )
    for area, run in result["fin_response"].items():
        finals = {off: h[-1] for off, h in run["heading_off_head_seas_deg"].items()}
        print(
            f"fin {area} m²: heading off head seas after {response_s:g} s: "
            + ", ".join(f"{off}° → {v:+.0f}°" for off, v in finals.items())
        )
    print(f"wrote {args.out / 'course_keeping.json'} and {args.out / 'course_keeping.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
