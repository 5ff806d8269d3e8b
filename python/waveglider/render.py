"""Frames of the glider for ``render_mode="rgb_array"`` and ``"human"``: a side view (x–z)
with the wave surface and a top view (x–y, with an arrow to the active goal on the goal
tasks), drawn with matplotlib's Agg backend."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Ellipse

FRAME_SIZE_PX = (640, 480)
VIEW_HALF_WIDTH_M = 4.0


def _rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Body-to-inertial rotation, ZYX convention."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _hull_outline(snap: dict[str, Any], rotation: np.ndarray) -> np.ndarray:
    """Points of the hull's x–z (body) outline, in inertial coordinates."""
    a, _, c = snap["semi_axes"]
    t = np.linspace(0.0, 2.0 * math.pi, 60)
    body = np.stack([a * np.cos(t), np.zeros_like(t), c * np.sin(t)])
    return np.asarray(snap["position"])[:, None] + rotation @ body


def _wing_segments(snap: dict[str, Any], rotation: np.ndarray) -> list[np.ndarray]:
    """Leading and trailing edge of each wing (inertial), and the hinge link."""
    chord = snap["chord"]
    lead = snap["hinge_chord_fraction"] * chord
    hx, hy, hz = snap["hinge"]
    position = np.asarray(snap["position"])
    segments = []
    for side, q in zip((1.0, -1.0), snap["joints"], strict=True):
        hinge = np.array([hx, side * hy, hz])
        edge = np.array([math.cos(q), 0.0, -math.sin(q)])
        points = np.stack([hinge + lead * edge, hinge - (chord - lead) * edge])
        segments.append(position + points @ rotation.T)
    return segments


def sea_caption(sea: Mapping[str, Any]) -> str:
    """The sea in words, from a reset info (or any mapping with its keys): H_s, T_p and the
    mean direction of an irregular sea, A and ω of a regular wave."""
    if "significant_height_m" in sea:
        return (
            f"Hs = {sea['significant_height_m']:.2f} m   Tp = {sea['peak_period_s']:.1f} s   "
            f"toward {sea['direction_deg']:.0f}°"
        )
    return f"A = {sea['amplitude_m']:.2f} m   ω = {sea['frequency_rad_s']:.2f} rad/s"


def _snapshot_sea(snap: Mapping[str, Any]) -> str:
    """The title's sea: ``snap["sea"]`` (a reset info) when given, else the regular wave of
    the snapshot; an irregular sea (no single amplitude) without ``snap["sea"]`` is named."""
    if "sea" in snap:
        return sea_caption(snap["sea"])
    if "amplitude" not in snap:
        return "irregular sea"
    if snap["amplitude"] == 0.0 and snap["frequency"] == 0.0:
        return "irregular sea"
    return sea_caption({"amplitude_m": snap["amplitude"], "frequency_rad_s": snap["frequency"]})


def snapshot(core: Any, index: int | None = None) -> dict[str, Any]:
    """The pose of a ``waveglider._core.Env`` (or of env ``index`` of a ``_core.Batch``) and
    its sea's surface across the side view, sampled by the core's sea (whatever its kind)."""
    take = core.snapshot if index is None else (lambda *a: core.snapshot(index, *a))
    x0 = take()["position"][0]
    xs = np.linspace(x0 - VIEW_HALF_WIDTH_M, x0 + VIEW_HALF_WIDTH_M, 200)
    snap = take(xs.tolist())
    snap["surface_x"] = xs
    return snap


class Renderer:
    """Draws snapshots of ``waveglider._core.Env`` into RGB arrays. A snapshot may carry
    ``"sea"``, the episode's reset info, to title an irregular sea by H_s, T_p and
    direction (:func:`sea_caption`)."""

    def __init__(self) -> None:
        width, height = FRAME_SIZE_PX
        self._figure = Figure(figsize=(width / 100, height / 100), dpi=100)
        self._canvas = FigureCanvasAgg(self._figure)
        self._window = None

    def frame(self, snap: dict[str, Any]) -> np.ndarray:
        """An (H, W, 3) uint8 image of the glider and the sea."""
        fig = self._figure
        fig.clear()
        side, top = fig.subplots(2, 1, height_ratios=(3, 2))
        rotation = _rotation(*snap["rpy"])
        x0 = snap["position"][0]
        tethered = snap.get("vehicle") == "tethered"
        if tethered:
            self._draw_side_tethered(side, snap, rotation)
        else:
            self._draw_side(side, snap, rotation, x0)
        self._draw_top(top, snap, rotation, x0)
        _, pitch, yaw = (math.degrees(v) for v in snap["rpy"])
        fig.suptitle(
            f"t = {snap['time']:.2f} s   {_snapshot_sea(snap)}   "
            f"pitch {pitch:+.1f}°   yaw {yaw:.0f}°   "
            f"L = {math.degrees(snap['limits'][0]):.0f}°/{math.degrees(snap['limits'][1]):.0f}°"
            f"   T = {snap['thrust']:.2f} N",
            fontsize=8,
        )
        fig.tight_layout()
        self._canvas.draw()
        return np.asarray(self._canvas.buffer_rgba())[..., :3].copy()

    @staticmethod
    def _draw_side(ax, snap: dict[str, Any], rotation: np.ndarray, x0: float) -> None:
        xs = np.asarray(snap["surface_x"])
        surface = np.asarray(snap["surface"])
        ax.fill_between(xs, surface, 2.0, color="#9ecae1")
        ax.plot(xs, surface, color="#3182bd", lw=1.5)
        hull = _hull_outline(snap, rotation)
        ax.fill(hull[0], hull[2], color="#fdae6b", ec="#e6550d", lw=1.0)
        for segment in _wing_segments(snap, rotation):
            ax.plot(segment[:, 0], segment[:, 2], color="#31a354", lw=3)
        hinge = np.asarray(snap["position"]) + rotation @ np.array([snap["hinge"][0], 0.0, 0.0])
        link = np.asarray(snap["position"]) + rotation @ np.array(
            [snap["hinge"][0], 0.0, snap["hinge"][2]]
        )
        ax.plot([hinge[0], link[0]], [hinge[2], link[2]], color="0.4", lw=1)
        ax.set_xlim(xs[0], xs[-1])
        ax.set_ylim(1.0, -0.8)  # NED: down is positive, drawn downward
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)", fontsize=7)
        ax.set_ylabel("z (m, down)", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.set_title("side view (waves travel →)", fontsize=8)

    @staticmethod
    def _draw_side_tethered(ax, snap: dict[str, Any], rotation: np.ndarray) -> None:
        """The tethered glider's side view: the float on the surface, the umbilical and the
        sub below, the sub's length drawn along its heading's projection."""
        xs = np.asarray(snap["surface_x"])
        surface = np.asarray(snap["surface"])
        sub = np.asarray(snap["sub_position"])
        depth = max(float(sub[2]), 1.0) + 1.5
        ax.fill_between(xs, surface, depth, color="#9ecae1")
        ax.plot(xs, surface, color="#3182bd", lw=1.5)
        hull = _hull_outline(snap, rotation)
        ax.fill(hull[0], hull[2], color="#fdae6b", ec="#e6550d", lw=1.0)
        float_at = np.asarray(snap["position"])
        ax.plot([float_at[0], sub[0]], [float_at[2], sub[2]], color="0.3", lw=1)
        half = 0.5 * snap["sub_length"] * math.cos(snap["sub_heading"] - snap["rpy"][2])
        ax.plot([sub[0] - half, sub[0] + half], [sub[2], sub[2]], color="#31a354", lw=4)
        ax.set_xlim(xs[0], xs[-1])
        ax.set_ylim(depth, -2.0)  # NED: down is positive, drawn downward
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)", fontsize=7)
        ax.set_ylabel("z (m, down)", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.set_title(f"side view: float, umbilical ({snap['tension']:.0f} N) and sub", fontsize=8)

    @staticmethod
    def _draw_top(ax, snap: dict[str, Any], rotation: np.ndarray, x0: float) -> None:
        a, b, _ = snap["semi_axes"]
        x, y, _ = snap["position"]
        yaw = math.degrees(snap["rpy"][2])
        ax.add_patch(Ellipse((x, y), 2 * a, 2 * b, angle=yaw, color="#fdae6b", ec="#e6550d"))
        if snap.get("vehicle") == "tethered":
            sx, sy, _ = snap["sub_position"]
            half = 0.5 * snap["sub_length"]
            heading = snap["sub_heading"]
            ax.plot(
                [sx - half * math.cos(heading), sx + half * math.cos(heading)],
                [sy - half * math.sin(heading), sy + half * math.sin(heading)],
                color="#31a354",
                lw=3,
            )
        else:
            for segment in _wing_segments(snap, rotation):
                ax.plot(segment[:, 0], segment[:, 1], color="#31a354", lw=3)
        goals = snap.get("waypoints") or []
        if goals:
            # An arrow toward the active goal (the station on the station task), its distance.
            k = min(int(snap.get("active_waypoint", 0)), len(goals) - 1)
            gx, gy = goals[k]
            distance = math.hypot(gx - x, gy - y)
            if distance > 1e-9:
                ux, uy = (gx - x) / distance, (gy - y) / distance
                tip = (x + 1.0 * ux, y + 1.0 * uy)
                ax.annotate(
                    "", tip, (x, y), arrowprops={"arrowstyle": "->", "color": "C3", "lw": 1.2}
                )
            label = f"goal {k + 1}/{len(goals)}" if len(goals) > 1 else "goal"
            ax.text(
                0.01,
                0.04,
                f"{label}: {distance:.1f} m",
                transform=ax.transAxes,
                fontsize=7,
                color="C3",
            )
        ax.set_xlim(x0 - VIEW_HALF_WIDTH_M, x0 + VIEW_HALF_WIDTH_M)
        ax.set_ylim(y - 1.2, y + 1.2)
        ax.set_aspect("equal")
        ax.invert_yaxis()  # NED: east (y) drawn downward so the view is seen from above
        ax.set_xlabel("x (m, north)", fontsize=7)
        ax.set_ylabel("y (m, east)", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.set_title("top view", fontsize=8)

    def show(self, frame: np.ndarray) -> None:
        """Shows a frame in a matplotlib window (``render_mode="human"``)."""
        import matplotlib.pyplot as plt

        if self._window is None:
            plt.ion()
            fig, ax = plt.subplots(figsize=(6.4, 4.8))
            ax.axis("off")
            self._window = (fig, ax.imshow(frame))
        else:
            self._window[1].set_data(frame)
        self._window[0].canvas.draw_idle()
        plt.pause(0.001)

    def close(self) -> None:
        """Closes the window, if any."""
        if self._window is not None:
            import matplotlib.pyplot as plt

            plt.close(self._window[0])
            self._window = None
