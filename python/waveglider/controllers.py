"""Classical controllers of every id: plain functions of the Gymnasium observation, written as
a marine engineer would, that a user can run as a scripted policy and that residual learning
builds on.

Each controller reads the observation by name from the id's exported layout
(``waveglider.spec(env_id)["observation"]``) and returns actions in [−1, 1]. They take a batch
of observations (n, obs_dim) and return (n, action_dim); the policies made by
:func:`heading_hold_policy`, :func:`controller_policy`, :func:`fixed_policy` and
:func:`classical_policy` also take a single observation (obs_dim,), as ``env.step`` wants it::

    import gymnasium as gym
    import waveglider
    from waveglider.controllers import GuidanceGains, controller_policy

    env = gym.make("WaveGliderWaypoint-v0")
    policy = controller_policy("WaveGliderWaypoint-v0", GuidanceGains(base_deg=30.0, kd_s=1.0))
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(policy(obs))

The regular-sea ids (``WaveGliderWings-v0``, ``WaveGlider-v0``; gains :class:`HeadingHoldGains`):

- :func:`heading_hold` — PD on the heading error and the yaw rate through *unequal* stop
  limits (the only steering the v0 vehicle has), around a base limit, optionally scheduled on
  the wave phase at the hull, L₀ + a cos(θ − φ₀); with the propeller (``WaveGlider-v0``) a
  constant thrust or one that falls with the surge speed.

The irregular-sea ids (gains :class:`GuidanceGains`; commands in degrees and newtons, mapped
through the id's action table):

- :func:`transit` (``WaveGlider-v1``, ``WaveGliderWings-v1``; the Rust autopilot holds the
  course with the rudder): a base stop limit scheduled on the sensed heave rate and pitch
  rate (the wave motion a glider can measure, no wave phase), and a thrust that is constant
  or falls with the speed over ground. With an env built with ``motion_history`` ≥ 1 the
  schedule can also use the heave and pitch *accelerations* (the last control step's change
  of the sensed rates): a rate and its derivative together place the schedule anywhere in the
  wave's cycle, an estimate of the wave phase from the sensed motion rather than its
  instantaneous rate alone (the ``*_wave`` controllers of the fast ids);
- :func:`waypoint` (``WaveGliderWaypoint-v0``): line-of-sight guidance — the rudder steers the
  *course over ground* (heading plus the crab angle the current causes) onto the bearing of
  the active waypoint, PD on the course error and the yaw rate; the stops and the thrust as in
  transit;
- :func:`station` (``WaveGliderStation-v0``): the same line-of-sight steering onto the
  station, with a speed command that grows with the distance outside a dead band (stops closed
  and no thrust inside it, so the glider drifts instead of overshooting).

The project tunes the gains on seeds disjoint from its held-out evaluation episodes and commits
them (``train/results/controllers.json`` and ``guidance.json`` in the repository; see
docs/training.md); a saved residual run records the gains it was trained on in its
``run.json``, and :func:`classical_policy` rebuilds its controller from them.

Their arithmetic is float64 with the core's own trigonometry (:mod:`waveglider.portable`), not
numpy's CPU-dispatched ``arctan2``/``cos``/``hypot``: a controller's actions, and so its
scores, have the same bits on every machine.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from functools import cache
from typing import Any

import numpy as np

import waveglider
from waveglider import portable
from waveglider.env import OBSERVATION_NAMES

BatchPolicy = Callable[[np.ndarray], np.ndarray]
"""Observations (n, obs_dim) → actions (n, action_dim) in [−1, 1]."""

# --- the regular-sea (v0) ids --------------------------------------------------------------

INDEX: dict[str, int] = {name: i for i, name in enumerate(OBSERVATION_NAMES)}
"""Observation name → column of the v0 ids' observation."""
LIMIT_MAX_DEG = 70.0
"""The v0 ids' largest stop limit (action +1)."""
THRUST_MAX_N = 2.0
"""The v0 ids' largest thrust (action +1)."""

V0_IDS: dict[str, bool] = {"WaveGliderWings-v0": False, "WaveGlider-v0": True}
"""The regular-sea ids and whether they have the propeller."""


@dataclass(frozen=True)
class HeadingHoldGains:
    """The heading hold's numbers (degrees for limits, radians for angles, N for thrust)."""

    base_deg: float = 20.0
    """L₀, the base stop limit."""
    kp_deg_per_rad: float = 0.0
    """Stop difference per radian of heading error (L₁ − L₂ = 2 u)."""
    kd_deg_per_rad_s: float = 0.0
    """Stop difference per rad/s of yaw rate."""
    schedule_deg: float = 0.0
    """a, the amplitude of the wave-phase schedule of L₀."""
    schedule_phase_rad: float = 0.0
    """φ₀, the wave phase at which L₀ is largest."""
    thrust_n: float = 0.0
    """Constant thrust (``WaveGlider-v0``)."""
    thrust_per_speed_n_s_m: float = 0.0
    """Thrust reduction per m/s of surge speed (speed-dependent thrust)."""


def wrap(angle: np.ndarray) -> np.ndarray:
    """``angle`` wrapped into [−π, π) (rad)."""
    return (angle + np.pi) % (2 * np.pi) - np.pi


def heading_hold(obs: np.ndarray, g: HeadingHoldGains, propeller: bool) -> np.ndarray:
    """Actions of the v0 ids for a batch of observations: unequal stops steer toward head
    seas, the base limit follows the wave phase, the thrust (with ``propeller``, the third
    action) is constant or falls with the surge speed."""
    obs = np.asarray(obs, dtype=np.float64)
    heading = portable.atan2(obs[:, INDEX["sin_heading"]], obs[:, INDEX["cos_heading"]])
    error = wrap(heading - np.pi)  # 0 heading into the waves
    rate = obs[:, INDEX["r"]]
    steer = g.kp_deg_per_rad * error + g.kd_deg_per_rad_s * rate
    phase = portable.atan2(obs[:, INDEX["sin_wave_phase"]], obs[:, INDEX["cos_wave_phase"]])
    base = g.base_deg + g.schedule_deg * portable.cos(phase - g.schedule_phase_rad)
    limits = np.clip(np.stack([base + steer, base - steer], axis=1), 0.0, LIMIT_MAX_DEG)
    actions = 2.0 * limits / LIMIT_MAX_DEG - 1.0
    if propeller:
        thrust = g.thrust_n - g.thrust_per_speed_n_s_m * obs[:, INDEX["u"]]
        thrust = np.clip(thrust, 0.0, THRUST_MAX_N)
        actions = np.concatenate([actions, (2.0 * thrust / THRUST_MAX_N - 1.0)[:, None]], axis=1)
    return actions.astype(np.float32)


def _batch_or_single(batch: BatchPolicy) -> BatchPolicy:
    """``batch`` that also takes one observation (obs_dim,) and returns one action."""

    def policy(obs: np.ndarray) -> np.ndarray:
        if np.ndim(obs) == 1:
            return batch(np.asarray(obs)[None, :])[0]
        return batch(obs)

    return policy


def heading_hold_policy(g: HeadingHoldGains, propeller: bool) -> BatchPolicy:
    """:func:`heading_hold` with gains ``g`` as a policy (``propeller``: ``WaveGlider-v0``)."""
    return _batch_or_single(lambda obs: heading_hold(obs, g, propeller))


# --- the irregular-sea ids -----------------------------------------------------------------


@cache
def layout(env_id: str, motion_history: int = 0) -> dict[str, int]:
    """Observation name → column of ``env_id``'s observation, from the core's spec (with
    ``motion_history``: of the env built with that option, whose history entries
    ``<channel>_prev<k>`` follow the id's own)."""
    if motion_history == 0:
        observation = waveglider.spec(env_id)["observation"]
    else:
        from waveglider.vector import WaveGliderVectorEnv

        venv = WaveGliderVectorEnv(1, env_id=env_id, motion_history=motion_history)
        observation = venv.task_spec["observation"]
        venv.close()
    return {o["name"]: i for i, o in enumerate(observation)}


@cache
def _history_width(env_id: str) -> int:
    """Observation entries one step of motion history adds."""
    return len(layout(env_id, 1)) - len(layout(env_id))


def layout_of(env_id: str, width: int) -> dict[str, int]:
    """The layout of an observation of ``width`` entries of ``env_id``: the id's own, or that
    of the env with as many steps of motion history as the extra entries make."""
    base = len(layout(env_id))
    extra, rest = divmod(width - base, _history_width(env_id)) if width > base else (0, 0)
    if width < base or rest:
        raise ValueError(
            f"observation: {env_id} observations have {base} entries plus a multiple of "
            f"{_history_width(env_id)} (motion_history), got {width}"
        )
    return layout(env_id, extra)


@cache
def action_table(env_id: str) -> tuple[tuple[str, float, float], ...]:
    """(name, low, high) of each action entry of ``env_id``, from the core's spec."""
    return tuple((a["name"], a["low"], a["high"]) for a in waveglider.spec(env_id)["actions"])


def to_actions(env_id: str, commands: Mapping[str, Any], n: int) -> np.ndarray:
    """Physical commands (by action name, in the action table's units; absent ones at their low
    end, all clipped to their range) → ``n`` rows of actions in [−1, 1]."""
    table = action_table(env_id)
    out = np.empty((n, len(table)), np.float32)
    for k, (name, low, high) in enumerate(table):
        value = np.clip(np.broadcast_to(commands.get(name, low), (n,)), low, high)
        out[:, k] = 2.0 * (value - low) / (high - low) - 1.0
    return out


@dataclass(frozen=True)
class GuidanceGains:
    """Every irregular-sea controller's numbers (each controller reads the ones it uses)."""

    base_deg: float = 25.0
    """L₀, the base stop limit of both wings."""
    heave_deg_per_m_s: float = 0.0
    """Stop change per m/s of heave rate (upward positive)."""
    pitch_rate_deg_per_rad_s: float = 0.0
    """Stop change per rad/s of pitch rate."""
    thrust_n: float = 0.0
    """Constant thrust (ids with a propeller)."""
    thrust_per_speed_n_s_m: float = 0.0
    """Thrust reduction per m/s of forward speed over ground."""
    kp: float = 1.0
    """Rudder (deg) per degree of course error."""
    kd_s: float = 0.0
    """Rudder (deg) per deg/s of yaw rate (damping)."""
    crab: float = 1.0
    """Weight of the crab angle in the course over ground (0: steer the heading)."""
    dead_band_m: float = 3.0
    """Station: distance inside which the glider idles."""
    ramp_m: float = 5.0
    """Station: distance over which the speed command ramps from idle to full."""
    heave_accel_deg_per_m_s2: float = 0.0
    """Stop change per m/s² of heave acceleration (the change of the sensed heave rate over
    the last control step; needs an env with ``motion_history`` ≥ 1)."""
    pitch_accel_deg_per_rad_s2: float = 0.0
    """Stop change per rad/s² of pitch acceleration (likewise, of the pitch rate q)."""

    @property
    def needs_history(self) -> bool:
        """Whether these gains read the motion history (an acceleration gain is set)."""
        return self.heave_accel_deg_per_m_s2 != 0.0 or self.pitch_accel_deg_per_rad_s2 != 0.0


def guidance_gains(entry: Mapping[str, Any]) -> GuidanceGains:
    """The :class:`GuidanceGains` of a mapping (a ``guidance.json`` or ``run.json`` entry);
    keys that are not gains are ignored, missing ones take their defaults."""
    known = {f.name for f in fields(GuidanceGains)}
    return GuidanceGains(**{k: v for k, v in entry.items() if k in known})


def stops_and_thrust(
    o: np.ndarray, ix: Mapping[str, int], g: GuidanceGains, drive: Any = 1.0, dt: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """The scheduled stop limit (deg) and thrust (N), scaled by ``drive`` ∈ [0, 1]; with
    acceleration gains, the rates' changes over the last control step of ``dt`` seconds
    (``*_prev1`` of the motion history) enter the schedule too."""
    limit = (
        g.base_deg
        + g.heave_deg_per_m_s * o[:, ix["heave_rate"]]
        + g.pitch_rate_deg_per_rad_s * o[:, ix["q"]]
    )
    if g.needs_history:
        if "heave_rate_prev1" not in ix:
            raise ValueError(
                "gains: heave_accel_deg_per_m_s2 / pitch_accel_deg_per_rad_s2 need an env "
                "built with motion_history >= 1, got observations without a motion history"
            )
        if dt <= 0.0:
            raise ValueError(f"dt: the control period must be positive, got {dt}")
        heave_accel = (o[:, ix["heave_rate"]] - o[:, ix["heave_rate_prev1"]]) / dt
        pitch_accel = (o[:, ix["q"]] - o[:, ix["q_prev1"]]) / dt
        limit = (
            limit
            + g.heave_accel_deg_per_m_s2 * heave_accel
            + g.pitch_accel_deg_per_rad_s2 * pitch_accel
        )
    thrust = g.thrust_n - g.thrust_per_speed_n_s_m * o[:, ix["ground_forward"]]
    return limit * drive, np.maximum(thrust, 0.0) * drive


@cache
def control_dt(env_id: str) -> float:
    """``env_id``'s control period (s), from the core's spec."""
    return float(waveglider.spec(env_id)["config"]["control_dt"])


def course_error(o: np.ndarray, ix: Mapping[str, int], g: GuidanceGains) -> np.ndarray:
    """Bearing of the goal minus the course over ground, both relative to the heading (rad,
    positive: the goal lies to starboard of the track)."""
    bearing = portable.atan2(o[:, ix["goal_starboard"]], o[:, ix["goal_forward"]])
    return wrap(bearing - g.crab * crab_angle(o, ix))


def crab_angle(o: np.ndarray, ix: Mapping[str, int]) -> np.ndarray:
    """The course over ground relative to the heading (rad, positive: the track lies to
    starboard of the heading); 0 below 0.05 m/s over ground."""
    forward, starboard = o[:, ix["ground_forward"]], o[:, ix["ground_starboard"]]
    moving = portable.hypot(forward, starboard) > 0.05
    return np.where(moving, portable.atan2(starboard, np.maximum(forward, 1e-3)), 0.0)


def rudder_deg(o: np.ndarray, ix: Mapping[str, int], g: GuidanceGains) -> np.ndarray:
    """PD of the course error and the yaw rate (deg, positive turns to starboard)."""
    error = np.degrees(course_error(o, ix, g))
    return g.kp * error - g.kd_s * np.degrees(o[:, ix["r"]])


def transit(obs: np.ndarray, g: GuidanceGains, env_id: str = "WaveGlider-v1") -> np.ndarray:
    """Scheduled stops and thrust; the course is the Rust autopilot's."""
    obs = np.asarray(obs, dtype=np.float64)
    ix = layout_of(env_id, obs.shape[1])
    limit, thrust = stops_and_thrust(obs, ix, g, dt=control_dt(env_id))
    commands = {"limit1": limit, "limit2": limit, "thrust": thrust}
    return to_actions(env_id, commands, obs.shape[0])


def waypoint(
    obs: np.ndarray, g: GuidanceGains, env_id: str = "WaveGliderWaypoint-v0"
) -> np.ndarray:
    """Line-of-sight guidance onto the active waypoint, scheduled stops and thrust."""
    return steered(obs, g, env_id, 1.0)


def station(obs: np.ndarray, g: GuidanceGains, env_id: str = "WaveGliderStation-v0") -> np.ndarray:
    """Line-of-sight onto the station, the speed command ramping with the distance outside
    the dead band."""
    obs = np.asarray(obs, dtype=np.float64)
    ix = layout_of(env_id, obs.shape[1])
    distance = portable.hypot(obs[:, ix["goal_forward"]], obs[:, ix["goal_starboard"]])
    drive = np.clip((distance - g.dead_band_m) / max(g.ramp_m, 1e-6), 0.0, 1.0)
    return steered(obs, g, env_id, drive)


def heading_offset_deg(o: np.ndarray, ix: Mapping[str, int], g: GuidanceGains) -> np.ndarray:
    """On an id whose autopilot steers toward the goal (``rudder="autopilot"``: the action is
    the heading it holds relative to the goal's bearing): the offset that puts the course
    over ground, not the heading, onto the bearing (minus ``crab`` × the crab angle, deg)."""
    return -g.crab * np.degrees(crab_angle(o, ix))


def steered(obs: np.ndarray, g: GuidanceGains, env_id: str, drive: Any) -> np.ndarray:
    """The rudder on the line of sight (or, where the autopilot steers toward the goal, its
    heading offset: :func:`heading_offset_deg`), the scheduled stops and thrust scaled by
    ``drive``."""
    obs = np.asarray(obs, dtype=np.float64)
    ix = layout_of(env_id, obs.shape[1])
    limit, thrust = stops_and_thrust(obs, ix, g, drive, control_dt(env_id))
    commands = {"limit1": limit, "limit2": limit, "thrust": thrust}
    if any(name == "heading_offset" for name, _, _ in action_table(env_id)):
        commands["heading_offset"] = heading_offset_deg(obs, ix, g)
    else:
        commands["rudder"] = rudder_deg(obs, ix, g)
    return to_actions(env_id, commands, obs.shape[0])


CONTROLLERS: dict[str, Callable[[np.ndarray, GuidanceGains, str], np.ndarray]] = {
    "Transit": transit,
    "Waypoint": waypoint,
    "Station": station,
}
"""The controller of each irregular-sea task kind (:func:`task_kind`)."""


def task_kind(env_id: str) -> str:
    """The kind of ``env_id``'s task: its spec's ``task`` without the version
    (``"TransitV2"`` → ``"Transit"``), shared by every id of one mission."""
    return re.sub(r"V\d+$", "", waveglider.spec(env_id)["task"])


def controller_policy(env_id: str, g: GuidanceGains) -> BatchPolicy:
    """The controller of ``env_id``'s task (:data:`CONTROLLERS`) with gains ``g``, as a policy."""
    controller = CONTROLLERS[task_kind(env_id)]
    return _batch_or_single(lambda obs: controller(obs, g, env_id))


def fixed_policy(env_id: str, limit_deg: float, thrust_n: float = 0.0) -> BatchPolicy:
    """Both stops at ``limit_deg`` and a constant thrust (the rudder, if any, centred)."""

    def policy(obs: np.ndarray) -> np.ndarray:
        commands = {"limit1": limit_deg, "limit2": limit_deg, "thrust": thrust_n, "rudder": 0.0}
        return to_actions(env_id, commands, obs.shape[0])

    return _batch_or_single(policy)


# --- any id --------------------------------------------------------------------------------


def classical_policy(env_id: str, gains: Mapping[str, Any]) -> BatchPolicy:
    """``env_id``'s classical controller with ``gains`` (a mapping, as ``run.json``,
    ``controllers.json`` and ``guidance.json`` hold them): the heading hold of the v0 ids, the
    controller of the task of the others. The base of residual learning."""
    if env_id in V0_IDS:
        return heading_hold_policy(HeadingHoldGains(**gains), V0_IDS[env_id])
    return controller_policy(env_id, guidance_gains(gains))
