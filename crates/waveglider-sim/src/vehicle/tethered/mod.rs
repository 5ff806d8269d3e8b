//! The Wave Glider as it is deployed: a surface float, an elastic umbilical and a submerged
//! sub ("wing rack") with several wing pairs on torsion springs between actuated stops, a
//! rudder and a thruster (docs/model.md §8).
//!
//! - [`params`]: its parameter table (symbol, unit, default, range, source), the SV2- and
//!   SV3-like presets;
//! - [`physics`]: the derived physics, the coordinates and the derivative;
//! - this module: [`Tethered`] as the step's [`Vehicle`] (for one glider and for a pack in
//!   lanes), and [`TetheredSimulator`], which integrates it with RK4 through the same step as
//!   the paper's vehicle ([`crate::step::run`], [`crate::vehicle::rk4`]) in the same [`Sea`];
//! - `pack`: its lane kernel, four gliders a pack ([`crate::simd::kernel::step_tethered_pack`]).
//!
//! ```
//! use waveglider_sim::params::{CurrentParams, SeaParams};
//! use waveglider_sim::vehicle::tethered::{TetheredParams, TetheredSimulator};
//! let mut sim = TetheredSimulator::new(TetheredParams::sv2(), SeaParams::default(),
//!     CurrentParams::default(), 0.01).unwrap();
//! sim.step(100).unwrap();
//! assert!(sim.tension() >= 0.0);
//! ```

mod pack;
pub(crate) use pack::step_pack_with;
pub mod params;
pub mod physics;
pub(crate) mod water;

use nalgebra::Vector3;

pub use params::{ROWS, Row, TetheredParams};
pub use physics::{Actuators, Coordinates, MAX_PAIRS, Outputs, Physics, WaterSampling};
use physics::{
    FLOAT_ATTITUDE, FLOAT_POSITION, FLOAT_RATE, FLOAT_VELOCITY, SUB_ATTITUDE, SUB_POSITION,
    SUB_RATE, SUB_VELOCITY, THRUST, THRUSTER_ENERGY, WING_ANGLES, WING_RATES,
};

use crate::error::{ConfigError, SimError};
use crate::params::{CurrentParams, SeaParams};
use crate::sea::{Sea, Water};
/// The tethered glider's commands: the paper vehicle's [`Command`](crate::sim::Command), its
/// stops those of the fore and the aft wing pairs (rad, in [0, `wing.limit_max_rad`]), its
/// thrust in [0, `thruster.max_n`] (N), its rudder in ±`rudder.max_rad` (rad).
pub use crate::sim::Command;
use crate::simd::{Lane, Select};
use crate::step::{self, Stop};
use crate::vehicle::Vehicle;

/// The default physics step (s): RK4 resolves the umbilical's axial mode (about 125 rad/s
/// with the SV2-like preset) at ω dt ≈ 1.25, inside its stability bound 2.8.
pub const DEFAULT_TETHERED_DT: f64 = 0.01;

/// The largest ω dt of a mode RK4 is asked to hold (its stability bound on the imaginary
/// axis is 2.83; the margin covers the modes' damping and their coupling).
pub const RK4_BOUND: f64 = 2.5;

/// The tethered glider, as the step sees it.
#[derive(Debug, Clone, Copy)]
pub struct Tethered;

/// What one physics step carries to the next (one glider's, or a pack's in lanes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Carried<T: Lane = f64> {
    /// The integrated coordinates.
    pub y: Coordinates<T>,
    /// t (s).
    pub time: T,
    /// The stop angles of the fore and the aft wing pairs (rad).
    pub limits: [T; 2],
    /// The rudder deflection (rad).
    pub rudder: T,
}

impl<T: Lane> Select<T> for Carried<T> {
    #[inline(always)]
    fn select(mask: T::Mask, a: Self, b: Self) -> Self {
        Carried {
            y: Select::select(mask, a.y, b.y),
            time: T::select(mask, a.time, b.time),
            limits: [
                T::select(mask, a.limits[0], b.limits[0]),
                T::select(mask, a.limits[1], b.limits[1]),
            ],
            rudder: T::select(mask, a.rudder, b.rudder),
        }
    }
}

crate::simd::pack_fields!(Carried {
    y,
    time,
    limits,
    rudder
});

/// What holds through a call's physics steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controls<T: Lane = f64> {
    /// The physics step (s).
    pub dt: T,
    /// The stop angle commands (rad).
    pub limits: [T; 2],
    /// The thrust command (N).
    pub thrust: T,
    /// The rudder command (rad).
    pub rudder: T,
    /// The stops' largest move in one step (rad).
    pub stop_move: T,
    /// The rudder's largest move in one step (rad).
    pub rudder_move: T,
    /// What an accepted step may do (the same for every lane of a pack: one physics).
    pub bounds: Bounds,
}

crate::simd::pack_fields!(Controls {
    dt,
    limits,
    thrust,
    rudder,
    stop_move,
    rudder_move
} keep {
    bounds
});

/// What an accepted state must be: the geometry the [`envelope`] is checked on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// The umbilical's attachments: under the float (float body) and on the sub (sub body; m).
    pub attachments: [Vector3<f64>; 2],
    /// The umbilical's unstretched length (m).
    pub tether_length: f64,
    /// The largest wing angle (rad).
    pub max_wing: f64,
    /// Active wing pairs.
    pub pairs: usize,
    /// The farthest either body may move in one step (m).
    pub reach: f64,
}

impl Bounds {
    /// Of `ph`, for the physics step `dt`.
    pub fn of(ph: &Physics, dt: f64) -> Self {
        Bounds {
            attachments: [ph.float_attachment, ph.sub_attachment],
            tether_length: ph.params.tether_length,
            max_wing: ph.params.wing_limit_max + envelope::WING_OVERSHOOT_RAD,
            pairs: ph.pairs,
            reach: envelope::MAX_SPEED_M_S * dt,
        }
    }
}

/// The bounds of a physically possible state: beyond them a step is refused.
pub mod envelope {
    /// What they bound, as a divergence names it.
    pub const WHAT: &str = "the float's and the sub's speeds and rates, the wing pairs' \
         angles and rates, the umbilical's stretch, the sub's depth and the float's heave; \
         docs/model.md §9 lists the bounds";
    /// Either body's speed (m/s).
    pub const MAX_SPEED_M_S: f64 = 15.0;
    /// Either body's angular rate (rad/s).
    pub const MAX_RATE_RAD_S: f64 = 30.0;
    /// A wing pair's rate (rad/s).
    pub const MAX_WING_RATE_RAD_S: f64 = 60.0;
    /// A wing pair's angle past its largest stop (rad).
    pub const WING_OVERSHOOT_RAD: f64 = 0.5;
    /// The umbilical's stretch (m).
    pub const MAX_STRETCH_M: f64 = 0.5;
    /// The sub's depth (m).
    pub const MAX_DEPTH_M: f64 = 60.0;
    /// The float's height above or depth below the mean surface (m).
    pub const MAX_FLOAT_HEAVE_M: f64 = 10.0;
}

#[inline(always)]
fn toward<T: Lane>(current: T, command: T, max_move: T) -> T {
    current + (command - current).clamp(-max_move, max_move)
}

/// Finite, per lane: v − v is 0 exactly for every finite v, NaN for NaN and ±∞.
#[inline(always)]
#[allow(clippy::eq_op)]
fn finite<T: Lane>(v: T) -> T::Mask {
    (v - v).eq_mask(T::zero())
}

/// Physically possible, per lane: finite, inside [`envelope`], each body moved within its
/// reach from `before`.
#[inline(always)]
fn physical<T: Lane>(before: &Coordinates<T>, x: &Carried<T>, b: &Bounds) -> T::Mask {
    use envelope::*;
    use physics::{norm, rotation_lanes, splat3, v3};
    let c = T::splat;
    let y = &x.y;
    let mut ok = finite(x.time) & finite(x.limits[0]) & finite(x.limits[1]) & finite(x.rudder);
    for k in 0..physics::COUNT {
        ok = ok & finite(y[k]);
    }
    for i in 0..b.pairs {
        ok = ok
            & y[WING_ANGLES + i].abs().le(c(b.max_wing))
            & y[WING_RATES + i].abs().le(c(MAX_WING_RATE_RAD_S));
    }
    let (pf, ps) = (v3(y, FLOAT_POSITION), v3(y, SUB_POSITION));
    let fa = pf
        + crate::simd::mat_vec(
            &rotation_lanes(y, FLOAT_ATTITUDE).0,
            &splat3(&b.attachments[0]),
        );
    let sa = ps
        + crate::simd::mat_vec(
            &rotation_lanes(y, SUB_ATTITUDE).0,
            &splat3(&b.attachments[1]),
        );
    let stretch = norm(&(sa - fa)) - c(b.tether_length);
    let moved =
        norm(&(pf - v3(before, FLOAT_POSITION))).max(norm(&(ps - v3(before, SUB_POSITION))));
    ok & norm(&v3(y, FLOAT_VELOCITY)).le(c(MAX_SPEED_M_S))
        & norm(&v3(y, SUB_VELOCITY)).le(c(MAX_SPEED_M_S))
        & norm(&v3(y, FLOAT_RATE)).le(c(MAX_RATE_RAD_S))
        & norm(&v3(y, SUB_RATE)).le(c(MAX_RATE_RAD_S))
        & pf.z.abs().le(c(MAX_FLOAT_HEAVE_M))
        & ps.z.abs().le(c(MAX_DEPTH_M))
        & stretch.le(c(MAX_STRETCH_M))
        & moved.le(c(b.reach))
        & y[THRUSTER_ENERGY].ge(before[THRUSTER_ENERGY])
}

fn rotation(y: &Coordinates, at: usize) -> nalgebra::Matrix3<f64> {
    physics::rotation(y, at).1
}

/// The coordinates with both attitudes scaled back to unit quaternions.
#[inline(always)]
fn with_unit_attitudes<T: Lane>(y: &Coordinates<T>) -> Coordinates<T> {
    let mut out = *y;
    for at in [FLOAT_ATTITUDE, SUB_ATTITUDE] {
        let n =
            (y[at] * y[at] + y[at + 1] * y[at + 1] + y[at + 2] * y[at + 2] + y[at + 3] * y[at + 3])
                .sqrt();
        for k in 0..4 {
            out[at + k] = y[at + k] / n;
        }
    }
    out
}

/// The tethered glider as the step's vehicle, for one glider (`f64`) or a pack of them in
/// lanes (the lane kernel, [`pack`]).
impl<T: Lane> Vehicle<T> for Tethered {
    type Physics = Physics;
    type Coordinates = Coordinates<T>;
    type Carried = Carried<T>;
    type Controls = Controls<T>;
    type Actuators = Actuators<T>;

    #[inline(always)]
    fn time(x: &Carried<T>) -> T {
        x.time
    }
    #[inline(always)]
    fn coordinates(x: &Carried<T>) -> &Coordinates<T> {
        &x.y
    }
    #[inline(always)]
    fn dt(c: &Controls<T>) -> T {
        c.dt
    }
    #[inline(always)]
    fn actuate(x: &Carried<T>, c: &Controls<T>) -> Actuators<T> {
        Actuators {
            limits: [
                toward(x.limits[0], c.limits[0], c.stop_move),
                toward(x.limits[1], c.limits[1], c.stop_move),
            ],
            thrust_cmd: c.thrust,
            rudder: toward(x.rudder, c.rudder, c.rudder_move),
        }
    }
    #[inline(always)]
    fn advance(
        x: &Carried<T>,
        c: &Controls<T>,
        a: &Actuators<T>,
        y: &Coordinates<T>,
    ) -> Carried<T> {
        Carried {
            y: with_unit_attitudes(y),
            time: x.time + c.dt,
            limits: a.limits,
            rudder: a.rudder,
        }
    }
    #[inline(always)]
    fn accepted(x: &Carried<T>, next: &Carried<T>, c: &Controls<T>) -> T::Mask {
        physical(&x.y, next, &c.bounds)
    }
    #[inline(always)]
    fn derivative<W: Water<T>>(
        physics: &Physics,
        sea: &W,
        t: T,
        y: &Coordinates<T>,
        a: &Actuators<T>,
    ) -> (Coordinates<T>, T::Mask) {
        let (dy, ok, _) = physics::derivative(physics, &physics::Through(sea), t, y, a);
        (dy, ok)
    }
}

/// The tethered glider in a sea, stepped by RK4 at a fixed physics step.
#[derive(Debug, Clone)]
pub struct TetheredSimulator {
    physics: Physics,
    sea: Sea,
    dt: f64,
    state: Carried,
    command: Command,
}

impl TetheredSimulator {
    /// At rest in its calm-water equilibrium at the origin, heading north, the wings level,
    /// in `sea` with `current`; `dt` the physics step (s).
    pub fn new(
        params: TetheredParams,
        sea: SeaParams,
        current: CurrentParams,
        dt: f64,
    ) -> Result<Self, ConfigError> {
        params.validate()?;
        if !(dt > 0.0 && dt <= 0.05) {
            return Err(ConfigError::OutOfRange {
                field: "dt".to_string(),
                value: dt,
                range: "(0, 0.05] s".to_string(),
            });
        }
        let physics = Physics::new(&params);
        let largest = Self::largest_dt(&physics);
        if dt > largest {
            return Err(ConfigError::OutOfRange {
                field: "dt".to_string(),
                value: dt,
                range: format!(
                    "(0, {largest:.4}] s for these parameters (RK4 holds their stiffest mode, {:.0} rad/s, while ω dt ≤ {RK4_BOUND})",
                    RK4_BOUND / largest
                ),
            });
        }
        let sea = Sea::new(&sea, &current)?;
        let state = Carried {
            y: Self::rest(&physics),
            time: 0.0,
            limits: [params.wing_limit; 2],
            rudder: 0.0,
        };
        let command = Command {
            limits: state.limits,
            thrust: 0.0,
            rudder: 0.0,
        };
        Ok(TetheredSimulator {
            physics,
            sea,
            dt,
            state,
            command,
        })
    }

    /// The largest physics step RK4 is stable at for `ph`: [`RK4_BOUND`] over the stiffest
    /// of its modes: a wing pair on its stop (√(k_stop / J_w)), the float and the sub on the
    /// umbilical (√(k_t (1/m_f + 1/m_s)), heave masses with their added mass), the float's
    /// heave on its waterplane (√(ρ g A / m_f)).
    pub fn largest_dt(ph: &Physics) -> f64 {
        let p = &ph.params;
        let stop = (p.wing_stop_stiffness / p.wing_inertia).sqrt();
        let tether =
            (p.tether_stiffness * (1.0 / ph.float.linear.z + 1.0 / ph.sub.linear.z)).sqrt();
        let heave = (p.water_density * p.gravity * p.float_length * p.float_beam
            / ph.float.linear.z)
            .sqrt();
        RK4_BOUND / stop.max(tether).max(heave)
    }

    /// The calm-water equilibrium at rest: the float's bottom as deep as its load needs,
    /// the sub straight below with the umbilical stretched by the sub's weight.
    pub fn rest(ph: &Physics) -> Coordinates {
        let p = &ph.params;
        let mut y = Coordinates::zeros();
        let draft = ph.float_volume / (p.float_length * p.float_beam);
        y[FLOAT_POSITION + 2] = draft - 0.5 * p.float_height;
        y[FLOAT_ATTITUDE] = 1.0;
        y[SUB_ATTITUDE] = 1.0;
        let hanging = p.sub_net_weight + 0.5 * p.tether_wet_weight();
        let length = p.tether_length + hanging / p.tether_stiffness;
        let fa = y[FLOAT_POSITION + 2] + ph.float_attachment.z;
        y[SUB_POSITION + 2] = fa + length - ph.sub_attachment.z;
        y
    }

    /// Replaces the sea and the current (the water's density and gravity must be the
    /// vehicle's own, `water.density_kg_m3` and `water.gravity_m_s2` of its table); a
    /// Wheeler-stretched sea is refused while the water is read [`WaterSampling::Local`].
    pub fn set_sea(&mut self, sea: SeaParams, current: CurrentParams) -> Result<(), ConfigError> {
        let p = &self.physics.params;
        for (field, value, own) in [
            ("sea.density_kg_m3", sea.density_kg_m3, p.water_density),
            ("sea.gravity_m_s2", sea.gravity_m_s2, p.gravity),
        ] {
            if value != own {
                return Err(ConfigError::OutOfRange {
                    field: field.to_string(),
                    value,
                    range: format!("{own} (the tethered glider's own water)"),
                });
            }
        }
        if self.physics.water == WaterSampling::Local
            && sea.stretching == crate::params::Stretching::Wheeler
        {
            return Err(ConfigError::Parse {
                message: "field `sea.stretching`: expected \"clamp\" while the water is read \
                          \"local\", got \"wheeler\""
                    .to_string(),
            });
        }
        self.sea.set(&sea, &current)
    }

    /// Starts over at rest in calm-water equilibrium: the float at `xy` (m, NED) and at its
    /// rest height plus `dz` (m, down), with roll, pitch and yaw `rpy` (rad); the sub hanging
    /// straight below its attachment with the float's heading, as deep as at rest; the fore
    /// and the aft stop groups' wing pairs at `wings` (rad), at rest; the stops at the
    /// preset's angle, no thrust, no rudder, the thruster's energy and the time zero.
    pub fn start(
        &mut self,
        xy: [f64; 2],
        dz: f64,
        rpy: [f64; 3],
        wings: [f64; 2],
    ) -> Result<(), SimError> {
        let ph = &self.physics;
        let rest = Self::rest(ph);
        let mut y = Coordinates::zeros();
        let float = Vector3::new(xy[0], xy[1], rest[FLOAT_POSITION + 2] + dz);
        let qf = nalgebra::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        let qs = nalgebra::UnitQuaternion::from_euler_angles(0.0, 0.0, rpy[2]);
        // The umbilical as long as at rest: the sub's attachment straight below the float's.
        let length = rest[SUB_POSITION + 2] + ph.sub_attachment.z
            - (rest[FLOAT_POSITION + 2] + ph.float_attachment.z);
        let attached = float + qf * ph.float_attachment;
        let sub = attached + Vector3::new(0.0, 0.0, length) - qs * ph.sub_attachment;
        for (at, v) in [(FLOAT_POSITION, float), (SUB_POSITION, sub)] {
            for k in 0..3 {
                y[at + k] = v[k];
            }
        }
        for (at, q) in [(FLOAT_ATTITUDE, qf), (SUB_ATTITUDE, qs)] {
            let q = q.into_inner();
            y[at] = q.w;
            y[at + 1] = q.i;
            y[at + 2] = q.j;
            y[at + 3] = q.k;
        }
        for i in 0..ph.pairs {
            y[WING_ANGLES + i] = wings[ph.group(i)];
        }
        let limit = ph.params.wing_limit;
        let next = Carried {
            y,
            time: 0.0,
            limits: [limit; 2],
            rudder: 0.0,
        };
        self.set_state(next)?;
        self.command = Command {
            limits: [limit; 2],
            thrust: 0.0,
            rudder: 0.0,
        };
        Ok(())
    }

    /// What a saved glider keeps besides its command: the coordinates, the time, the stops
    /// and the rudder.
    pub fn state(&self) -> Carried {
        self.state
    }

    /// Checks a caller's state: every entry finite, unit attitudes (to 10⁻⁹), the stops in
    /// [0, `wing.limit_max_rad`], the rudder within ±`rudder.max_rad`, the time and the
    /// thruster's energy not negative, the wing pairs this preset lacks at zero, the
    /// thrust in [0, `thruster.max_n`] and the state inside the [`envelope`]. The error
    /// names the entry, the range and the value.
    pub fn check_state(&self, state: &Carried) -> Result<(), SimError> {
        let p = &self.physics.params;
        let y = &state.y;
        if let Some(k) = (0..y.len()).find(|&k| !y[k].is_finite()) {
            return Err(SimError::NotFinite {
                name: format!("coordinates[{k}]"),
                value: y[k],
            });
        }
        let range = crate::checks::check_range;
        range("time", state.time, 0.0, f64::MAX)?;
        range("limits[0]", state.limits[0], 0.0, p.wing_limit_max)?;
        range("limits[1]", state.limits[1], 0.0, p.wing_limit_max)?;
        range("rudder", state.rudder, -p.rudder_max, p.rudder_max)?;
        range("thruster_energy", y[THRUSTER_ENERGY], 0.0, f64::MAX)?;
        range("thrust", y[THRUST], 0.0, p.thrust_max)?;
        for (name, at) in [
            ("|float_attitude|", FLOAT_ATTITUDE),
            ("|sub_attitude|", SUB_ATTITUDE),
        ] {
            let n = (y[at] * y[at]
                + y[at + 1] * y[at + 1]
                + y[at + 2] * y[at + 2]
                + y[at + 3] * y[at + 3])
                .sqrt();
            range(name, n, 1.0 - 1e-9, 1.0 + 1e-9)?;
        }
        // The pairs this preset lacks (named only when one is not zero: a checked state
        // allocates nothing).
        for i in self.physics.pairs..MAX_PAIRS {
            for k in [WING_ANGLES + i, WING_RATES + i] {
                if y[k] != 0.0 {
                    range(&format!("coordinates[{k}]"), y[k], 0.0, 0.0)?;
                }
            }
        }
        let mut bounds = Bounds::of(&self.physics, self.dt);
        bounds.reach = f64::INFINITY;
        if !physical(&state.y, state, &bounds) {
            return Err(SimError::Diverged {
                time: state.time,
                envelope: envelope::WHAT,
            });
        }
        Ok(())
    }

    /// Puts back a saved state (checked with [`TetheredSimulator::check_state`]); the
    /// command is kept.
    pub fn set_state(&mut self, state: Carried) -> Result<(), SimError> {
        self.check_state(&state)?;
        self.state = state;
        Ok(())
    }

    /// Reads the water as `water` says from now on ([`WaterSampling`]); `Local` needs the
    /// sea's clamp attenuation (a Wheeler-stretched sea is refused, naming the field).
    pub fn set_water(&mut self, water: WaterSampling) -> Result<(), ConfigError> {
        if water == WaterSampling::Local
            && self.sea.params().stretching == crate::params::Stretching::Wheeler
        {
            return Err(ConfigError::Parse {
                message: "field `water`: expected \"points\" with `sea.stretching = \"wheeler\"` \
                          (\"local\" expands the clamp's attenuation), got \"local\""
                    .to_string(),
            });
        }
        self.physics.water = water;
        Ok(())
    }

    /// Where the derivative reads the water.
    pub fn water(&self) -> WaterSampling {
        self.physics.water
    }

    /// The physics.
    pub fn physics(&self) -> &Physics {
        &self.physics
    }

    /// The sea.
    pub fn sea(&self) -> &Sea {
        &self.sea
    }

    /// The physics step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The time (s).
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// The integrated coordinates ([`physics`]'s layout).
    pub fn coordinates(&self) -> &Coordinates {
        &self.state.y
    }

    /// The float's position (inertial NED, m).
    pub fn float_position(&self) -> Vector3<f64> {
        physics::v3(&self.state.y, FLOAT_POSITION)
    }

    /// The float's velocity over ground (inertial NED, m/s).
    pub fn float_velocity(&self) -> Vector3<f64> {
        let y = &self.state.y;
        rotation(y, FLOAT_ATTITUDE) * physics::v3(y, FLOAT_VELOCITY)
    }

    /// The sub's position (inertial NED, m).
    pub fn sub_position(&self) -> Vector3<f64> {
        physics::v3(&self.state.y, SUB_POSITION)
    }

    /// The float's heading (rad, from north toward east).
    pub fn heading(&self) -> f64 {
        let r = rotation(&self.state.y, FLOAT_ATTITUDE);
        r[(1, 0)].atan2(r[(0, 0)])
    }

    /// The sub's heading (rad, from north toward east).
    pub fn sub_heading(&self) -> f64 {
        let r = rotation(&self.state.y, SUB_ATTITUDE);
        r[(1, 0)].atan2(r[(0, 0)])
    }

    /// The wing pairs' angles (rad).
    pub fn wing_angles(&self) -> [f64; MAX_PAIRS] {
        std::array::from_fn(|i| self.state.y[WING_ANGLES + i])
    }

    /// The thruster's energy so far (J).
    pub fn thruster_energy(&self) -> f64 {
        self.state.y[THRUSTER_ENERGY]
    }

    /// The thrust (N).
    pub fn thrust(&self) -> f64 {
        self.state.y[THRUST]
    }

    /// The derivative's outputs at the current state (the umbilical's tension, …).
    pub fn outputs(&self) -> Outputs {
        let a = Actuators {
            limits: self.state.limits,
            thrust_cmd: self.command.thrust,
            rudder: self.state.rudder,
        };
        let sea = physics::Through(&self.sea);
        physics::derivative(&self.physics, &sea, self.state.time, &self.state.y, &a).2
    }

    /// The thruster's largest electrical power (W): its ideal power T^1.5 / √(2ρA) at
    /// the largest thrust (the thrust lags toward a command within [0, T_max]).
    pub fn max_thruster_power(&self) -> f64 {
        let p = &self.physics.params;
        p.thrust_max.powf(1.5) / (2.0 * p.water_density * p.thrust_disk_area).sqrt()
    }

    /// The umbilical's tension now (N).
    pub fn tension(&self) -> f64 {
        self.outputs().tension
    }

    /// The mechanical energy in calm water ([`physics::calm_energy`]).
    pub fn calm_energy(&self) -> f64 {
        physics::calm_energy(&self.physics, &self.state.y)
    }

    /// Sets the coordinates (both attitudes made unit), keeping the time, or says why
    /// they are not physically possible.
    pub fn set_coordinates(&mut self, y: Coordinates) -> Result<(), SimError> {
        let next = Carried {
            y: with_unit_attitudes(&y),
            ..self.state
        };
        let mut bounds = Bounds::of(&self.physics, self.dt);
        bounds.reach = f64::INFINITY;
        if !physical(&next.y, &next, &bounds) {
            return Err(SimError::Diverged {
                time: self.state.time,
                envelope: envelope::WHAT,
            });
        }
        self.state = next;
        Ok(())
    }

    /// The command held from now on, or an error naming the value out of its range.
    pub fn set_command(&mut self, command: Command) -> Result<(), SimError> {
        let p = &self.physics.params;
        let check = crate::checks::check_range;
        check("limits[0]", command.limits[0], 0.0, p.wing_limit_max)?;
        check("limits[1]", command.limits[1], 0.0, p.wing_limit_max)?;
        check("thrust", command.thrust, 0.0, p.thrust_max)?;
        check("rudder", command.rudder, -p.rudder_max, p.rudder_max)?;
        self.command = command;
        Ok(())
    }

    /// The command held.
    pub fn command(&self) -> Command {
        self.command
    }

    fn controls(&self) -> Controls {
        let p = &self.physics.params;
        Controls {
            dt: self.dt,
            limits: self.command.limits,
            thrust: self.command.thrust,
            rudder: self.command.rudder,
            stop_move: p.wing_limit_rate * self.dt,
            rudder_move: p.rudder_rate * self.dt,
            bounds: Bounds::of(&self.physics, self.dt),
        }
    }

    /// `n` physics steps through the vehicle seam ([`step::run`] with [`crate::vehicle::rk4`]).
    /// A refused step keeps the last accepted state and returns [`SimError::Diverged`].
    pub fn step(&mut self, n: usize) -> Result<(), SimError> {
        let controls = self.controls();
        let (physics, sea) = (&self.physics, &self.sea);
        let mut outcome = Ok(());
        let local = physics.water == WaterSampling::Local;
        step::run::<Tethered, f64>(
            &mut self.state,
            true,
            &controls,
            n,
            |t, y, h, a| {
                if local {
                    // The sea summed once this step near each body, each stage shifted from it.
                    let near = water::NearWater::new(sea, physics, t, y);
                    crate::vehicle::rk4::<f64, Tethered, _>(physics, &near, t, y, h, a)
                } else {
                    crate::vehicle::rk4::<f64, Tethered, Sea>(physics, sea, t, y, h, a)
                }
            },
            |_, time, why: Stop| outcome = Err(why.error(time, envelope::WHAT)),
        );
        outcome
    }
}

#[cfg(test)]
mod tests;
