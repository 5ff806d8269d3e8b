"""The irregular-sea tasks: ``WaveGlider-v1`` / ``WaveGliderWings-v1`` (upwave transit),
``WaveGliderWaypoint-v0`` and ``WaveGliderStation-v0``, and the same tasks on the fast
physics, ``WaveGlider-v2`` / ``WaveGliderWings-v2``, ``WaveGliderWaypoint-v1`` and
``WaveGliderStation-v1``; and the tethered glider's (float, umbilical and winged sub):
``WaveGliderTethered-v0``, ``WaveGliderTetheredWaypoint-v0`` and
``WaveGliderTetheredStation-v0``.

Their docstrings' tables (actions, observation, arguments) are written from the Rust core's
spec of each id when this module is imported, so they cannot drift from it."""

from __future__ import annotations

import math
from typing import Any, ClassVar

from waveglider import _core
from waveglider.env import WaveGliderEnv


def _number(x: Any) -> str:
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, float):
        for value, name in ((math.pi, "π"), (math.pi / 2, "π/2")):
            if abs(abs(x) - value) < 1e-6:
                return ("-" if x < 0 else "") + name
        return f"{x:g}"
    if isinstance(x, list):
        return "(" + ", ".join(_number(v) for v in x) + ")"
    if isinstance(x, dict):
        return "{}" if not x else str(x)
    return repr(x) if isinstance(x, str) else str(x)


def action_table(spec: dict[str, Any]) -> str:
    """The markdown table of an id's actions."""
    rows = ["| Num | Action | Min | Max | Maps onto | Unit |", "|---|---|---|---|---|---|"]
    for i, a in enumerate(spec["actions"]):
        rows.append(
            f"| {i} | {a['description']} | -1 | 1 | {a['name']} ∈ [{_number(a['low'])}, "
            f"{_number(a['high'])}] | {a['unit']} |"
        )
    return "\n".join(rows)


def observation_table(spec: dict[str, Any]) -> str:
    """The markdown table of an id's observation (name, bounds, unit, noise at 1×)."""
    rows = [
        "| Num | Observation | Min | Max | Unit | Noise σ at ``sensor_noise=1`` |",
        "|---|---|---|---|---|---|",
    ]
    for i, e in enumerate(spec["observation"]):
        rows.append(
            f"| {i} | {e['name']} | {_number(e['low'])} | {_number(e['high'])} | {e['unit']} | "
            f"{_number(e['noise'])} |"
        )
    return "\n".join(rows)


def argument_table(spec: dict[str, Any]) -> str:
    """The markdown table of an id's arguments and defaults."""
    rows = ["| Argument | Default |", "|---|---|"]
    for name in spec["arguments"]:
        rows.append(f"| ``{name}`` | {_number(spec['defaults'][name])} |")
    rows.append(f"| ``vehicle`` | None: the ``{spec['default_vehicle']}`` preset |")
    rows.append(
        "| ``numeric_info`` | False (True: numbers only; no ``termination`` name in the step "
        "info, reset ``waypoints`` a float64 array (k, 2)) |"
    )
    return "\n".join(rows)


_SHARED = """
    ## Observation Space

    What a real glider measures: an attitude and heading reference (roll, pitch, body rates,
    compass heading ψ, clockwise from +x), GPS (velocity over ground in the heading frame; the
    goal in the body frame), a pressure sensor (depth of the hull centre below the local
    surface, and heave rate), the wings' angles and rates, the stop, thrust and rudder states,
    and a wave sensor's sea-state estimate (H_s, T_p and the direction the mean waves come
    from, relative to the heading; ``observe_sea_state=False`` drops it). No wave phase and
    nothing of the future. ``sensor_noise=k`` adds seeded Gaussian noise of k × σ to each
    channel (σ below; for sin/cos pairs σ is of the angle). Every entry is clipped to its
    bounds. ``env.unwrapped.observation_names`` lists the names; ``waveglider.spec(id)`` the
    whole layout.

{observation_table}

    ## Starting State

    The hull at (0, 0, 0.05) m at rest, stops at the vehicle's configured limit, plus uniform
    noise of ±0.01 m on the height, ±2° on the yaw and ±2° on each wing angle. Per episode the
    env draws, from its own seeded stream: H_s ~ U[0.4, 0.85] m, T_p ~ U[2, 4.5] s (the
    paper's energy range; JONSWAP, γ = 3.3, 32 components), the cos-2s spreading s
    log-uniform in [1, 100] (short- to nearly long-crested), the mean direction the waves
    travel toward θ ~ U[-30°, 30°] from +x, a current of speed U[0, 0.2] m/s (station:
    [0, 0.1]) toward a uniform direction, and the sea's own seed. ``reset(options=...)`` fixes
    any of ``significant_height_m``, ``peak_period_s``, ``direction_deg``, ``spreading_s``,
    ``current_speed_m_s``, ``current_direction_deg``; the reset ``info`` reports every draw
    (and the goals, and the model factors of ``randomize``).

    ## Domain Randomisation

    ``randomize={{"foil_lift": (0.8, 1.2), "hull_damping": (0.7, 1.3), ...}}`` draws factors
    on model parameters per episode, uniform in each range, from the env's stream: ``hull_damping``
    (linear and quadratic), ``foil_lift``, ``foil_drag`` (every foil), ``joint_friction``,
    ``stop_stiffness``, ``propeller_efficiency``. The model changes in place (no rebuild, no
    allocation); the ranges' extremes are checked for stability at construction. Mass, added
    mass and reserve buoyancy enter the model's precomputed inertia and are not randomised.

    ## Episode End

    - Termination: ``"diverged"`` (a physics step left the physical envelope), ``"capsized"``
      (\\|roll\\| or \\|pitch\\| beyond ``capsize_angle_deg``), ``"sank"`` (deeper than
      ``max_depth_m`` below the local surface){completed}; ``info["termination"]`` names it
      (``""`` otherwise) and ``info["termination_code"]`` (``numpy.uint8``) is its index in
      ``waveglider.spec(id)["termination_names"]``.
    - Truncation: after ``max_episode_steps`` steps, by the env itself; with ``gym.make(id,
      max_episode_steps=N)`` by Gymnasium's ``TimeLimit`` at N.

    ## Arguments

{argument_table}

    Bad values raise ``waveglider.ConfigError`` naming the argument.
"""

_TRANSIT = (
    """The glider crossing irregular, directional seas against the mean waves, with a current.

    ## Description

    The ``stabilised`` vehicle (the paper's glider with a rudder and a fixed fin) makes way
    along the course −x (heading 180°) while the waves come from within ±30° of dead ahead
    and a current sets it off. Steering is as on real gliders: with ``rudder="autopilot"``
    (default) a PD autopilot in the core holds the course with the rudder (δ = −K_p e − K_d r,
    K_p = 10, K_d = 5 s; e the heading error), so the agent's actions are the mission's own (the
    wings' stops and the propeller) and its gain must come from harvesting the waves better;
    ``rudder="action"`` adds the rudder as a further action. ``WaveGliderWings-v1`` has no
    propeller action.

    ## Action Space

    ``Box(-1, 1, (n,), float32)``, each entry mapped linearly onto its range (positive rudder
    turns to starboard, ψ increasing); finite values outside [-1, 1] are clipped, NaN or
    infinite values raise ``waveglider.InvalidInputError``.

{action_table}

    ## Rewards

    Per step: ``reward = reward_progress + reward_energy``, with ``reward_progress`` the
    distance made good over ground along the course (−Δx, m) and ``reward_energy = −
    energy_weight × energy_j`` the price of the propeller's and the rudder's electrical energy
    during the step (J). ``info`` reports both terms, ``progress_m`` and ``energy_j``.
    Main metric: mean speed made good (m/s).
"""
    + _SHARED.replace("{completed}", "")
    + """
    ## Version History

    - v1: irregular, directional seas with a current; the ``stabilised`` vehicle with a rudder
      autopilot; observations a real glider measures (no wave phase); sensor noise; domain
      randomisation. ``WaveGlider-v0`` (one regular wave from dead ahead) is unchanged.
    - v2: the same task on the fast physics (the ``stabilised-fast`` vehicle: the
      ``rk4-split`` integrator and the incremental sea sum, at a 10 ms physics step); its
      main metric is the episode return. v1 is unchanged.
"""
)

_WAYPOINT = (
    """The glider flying a course of waypoints all around the compass relative to the waves.

    ## Description

    A course of ``waypoint_count`` (4) waypoints, each leg 20–30 m long at a bearing relative
    to the upwave direction of head seas (0°), beam seas (±90°) and following seas (180°), in
    a shuffled order with ±15° jitter, so every course sails every point of sailing. The glider
    starts heading for the first. A waypoint is reached within ``arrival_radius_m`` (5 m); the
    next then becomes active. By default the agent steers the rudder itself
    (``rudder="action"``); with ``rudder="autopilot"`` the last action entry is instead the
    heading the autopilot holds, relative to the bearing of the active waypoint (0: straight
    at it).

    ## Action Space

    ``Box(-1, 1, (n,), float32)``, mapped linearly (positive rudder and heading offset turn to
    starboard).

{action_table}

    ## Rewards

    Per step: ``reward = reward_progress + reward_energy + reward_arrival``: the reduction of
    the distance to the active waypoint (m), minus ``energy_weight`` × the propeller's and
    rudder's energy (J), plus ``arrival_bonus`` (10) on reaching a waypoint. ``info`` reports
    the terms, ``distance_m`` and ``waypoint`` (the active index). Main metric: the fraction of
    waypoints reached, then the time taken.
"""
    + _SHARED.replace("{completed}", '; ``"completed"`` once the last waypoint is reached')
    + """
    The episode is 2400 steps (600 s): four legs of up to 30 m at 0.2 m/s made good.

    ## Version History

    - v0: initial version.
    - v1: the fast physics (as transit v2); eight legs of 40–100 m in 4800 steps (1200 s),
      currents up to 0.3 m/s; the main metric is the episode return. v0 is unchanged.
"""
)

_STATION = (
    """The glider holding station near a point in waves and a current it can overcome.

    ## Description

    The station is where the glider starts; the current (up to 0.1 m/s by default, a fraction
    of what the vehicle makes through the water) and the waves set it off. By default the agent
    steers the rudder (``rudder="action"``); with ``rudder="autopilot"`` the last action entry
    is the heading the autopilot holds, relative to the bearing of the station.

    ## Action Space

    ``Box(-1, 1, (n,), float32)``, mapped linearly (positive rudder and heading offset turn to
    starboard).

{action_table}

    ## Rewards

    Per step: ``reward = reward_distance + reward_energy``, with ``reward_distance = −
    control_dt × d / station_radius_m`` (d the distance to the station after the step, m) and
    ``reward_energy`` as in v1. ``info`` reports the terms and ``distance_m``. Main metric:
    the mean distance from the station (m; lower is better).
"""
    + _SHARED.replace("{completed}", "")
    + """
    The episode is 960 steps (240 s).

    ## Version History

    - v0: initial version.
    - v1: the fast physics (as transit v2); currents up to 0.25 m/s; the main metric is the
      episode return. v0 is unchanged.
"""
)


def _document(cls: type, template: str) -> type:
    spec = _core.spec(cls.default_env_id)
    indent = "    "

    def block(text: str) -> str:
        return "\n".join(indent + line for line in text.splitlines())

    cls.__doc__ = template.format(
        action_table=block(action_table(spec)),
        observation_table=block(observation_table(spec)),
        argument_table=block(argument_table(spec)),
    )
    return cls


class WaveGliderTransitEnv(WaveGliderEnv):
    default_env_id: ClassVar[str] = "WaveGlider-v1"


class WaveGliderWaypointEnv(WaveGliderEnv):
    default_env_id: ClassVar[str] = "WaveGliderWaypoint-v0"


class WaveGliderStationEnv(WaveGliderEnv):
    default_env_id: ClassVar[str] = "WaveGliderStation-v0"


_document(WaveGliderTransitEnv, _TRANSIT)
_document(WaveGliderWaypointEnv, _WAYPOINT)
_document(WaveGliderStationEnv, _STATION)


_TETHERED_SHARED = """
    ## Observation Space

    What the float's sensors measure, as on the paper's vehicle's ids (the float is the
    surface body: its attitude, rates, compass heading, velocity over ground, depth below the
    local surface and heave rate); the two wing entries are the means of the fore and the aft
    wing pairs' angles and rates; then the stops, the thrust, the rudder and the sea-state
    estimate. ``waveglider.spec(id)`` lists the whole layout.

{observation_table}

    ## Starting State

    The float at (0, 0) at its calm-water draft (±0.01 m), heading upwave (±2°; on the goal
    tasks toward the first goal), the sub hanging straight below on the taut umbilical with
    the float's heading, the wing groups at ±2°, everything at rest. Per episode the env draws
    H_s ~ U[0.5, 2] m and T_p ~ U[6, 10] s (JONSWAP, γ = 3.3, 32 components), the spreading,
    the direction and the current as the paper vehicle's ids do. ``reset(options=...)`` fixes
    any of them.

    ## Episode End

    As on the paper vehicle's ids, for the float: ``"diverged"``, ``"capsized"`` (the float's
    \\|roll\\| or \\|pitch\\| beyond ``capsize_angle_deg``), ``"sank"``{completed}; truncation
    after ``max_episode_steps``. The model takes no domain randomisation (``randomize`` must
    stay empty).

    ## Arguments

{argument_table}

    ``vehicle``: None (the ``sv3`` preset), ``"sv2"`` / ``"sv3"``, or a dict of the
    tethered glider's parameter keys (``waveglider.TetheredSimulator.table()``) with
    ``preset`` and ``water`` (``"local"``, default, or ``"points"``). Bad values raise
    ``waveglider.ConfigError`` naming the argument.
"""

_TETHERED = (
    """The tethered Wave Glider (a surface float towed by a winged sub on an umbilical)
    making way against irregular seas.

    ## Description

    The SV3-like glider: a float at the surface, an 8 m umbilical, a sub with six wing pairs
    on torsion springs between actuated stops (the fore three and the aft three share a
    stop), a rudder and a thruster on the sub (docs/model.md §9). It makes way along the
    course −x (heading 180°) with the waves from within ±30° of dead ahead and a current. As
    on ``WaveGlider-v2``, a PD autopilot (``rudder="autopilot"``) holds the course with the
    rudder, steering by the sub's heading (the body the rudder turns); the agent commands the
    two stop groups and the thrust. Physics: RK4 at 10 ms, the water read once a step near
    each body (``water="local"``).

    ## Action Space

    ``Box(-1, 1, (n,), float32)``, each entry mapped linearly onto its range.

{action_table}

    ## Rewards

    As ``WaveGlider-v2``: per step the distance the float made good along −x (m) minus
    ``energy_weight`` × the thruster's electrical energy (J). Main metric: the episode return.
"""
    + _TETHERED_SHARED.replace("{completed}", "")
    + """
    The episode is 480 steps (120 s).

    ## Version History

    - v0: initial version.
"""
)

_TETHERED_WAYPOINT = (
    """The tethered Wave Glider flying a course of waypoints all around the compass.

    ## Description

    ``WaveGliderWaypoint-v1``'s task (eight legs of 40–100 m, bonus on each arrival) for the
    SV3-like tethered glider. As a deployed glider navigates, the autopilot steers the sub
    toward the active waypoint (``rudder="autopilot"``, the default here): the agent's last
    action is the heading it holds relative to the waypoint's bearing (0: straight at it).
    ``rudder="action"`` gives the agent the sub's rudder instead (the float's observation
    does not hold the sub's heading: a rudder law steered from it did badly, docs/tasks.md).

    ## Action Space

    ``Box(-1, 1, (n,), float32)``, mapped linearly (positive heading offset to starboard).

{action_table}

    ## Rewards

    As ``WaveGliderWaypoint-v1``: the reduction of the distance to the active waypoint (m),
    minus ``energy_weight`` × the thruster's energy (J), plus ``arrival_bonus`` on each
    arrival. Main metric: the episode return.
"""
    + _TETHERED_SHARED.replace("{completed}", ', ``"completed"``')
    + """
    The episode is 4800 steps (1200 s).

    ## Version History

    - v0: initial version.
"""
)

_TETHERED_STATION = (
    """The tethered Wave Glider holding station near a point.

    ## Description

    ``WaveGliderStation-v1``'s task (currents up to 0.25 m/s) for the SV3-like tethered
    glider, on the autopilot as ``WaveGliderTetheredWaypoint-v0``: the agent's last action
    is the heading it holds relative to the station's bearing.

    ## Action Space

    ``Box(-1, 1, (n,), float32)``, mapped linearly (positive heading offset to starboard).

{action_table}

    ## Rewards

    As ``WaveGliderStation-v1``: ``−control_dt × d / station_radius_m`` per step (d the
    float's distance to the station, m) minus ``energy_weight`` × the thruster's energy (J).
    Main metric: the episode return.
"""
    + _TETHERED_SHARED.replace("{completed}", "")
    + """
    The episode is 960 steps (240 s).

    ## Version History

    - v0: initial version.
"""
)


class WaveGliderTetheredTransitEnv(WaveGliderEnv):
    default_env_id: ClassVar[str] = "WaveGliderTethered-v0"


class WaveGliderTetheredWaypointEnv(WaveGliderEnv):
    default_env_id: ClassVar[str] = "WaveGliderTetheredWaypoint-v0"


class WaveGliderTetheredStationEnv(WaveGliderEnv):
    default_env_id: ClassVar[str] = "WaveGliderTetheredStation-v0"


_document(WaveGliderTetheredTransitEnv, _TETHERED)
_document(WaveGliderTetheredWaypointEnv, _TETHERED_WAYPOINT)
_document(WaveGliderTetheredStationEnv, _TETHERED_STATION)
