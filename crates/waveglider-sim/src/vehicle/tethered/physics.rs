//! The tethered glider's equations (docs/model.md §8): two rigid bodies in Kirchhoff's form
//! (body-frame velocities, a diagonal generalized inertia with the added mass at the centre
//! of gravity), the sub's wing pairs as hinged plates on torsion springs between actuated
//! stops, and an elastic, tension-only umbilical between them.

use nalgebra::{Matrix3, Quaternion, SVector, UnitQuaternion, Vector3};

use crate::loads::joint_torque;
use crate::model::JointModel;
use crate::sea::{FlowSample, LocalFlow, Water};
use crate::simd::{Lane, Select, cross, dot, mat_vec, scaled, tr_mul};

use super::params::TetheredParams;

/// Wing pairs the coordinates hold room for; `wing.pairs` of them are active.
pub const MAX_PAIRS: usize = 6;
/// Float columns along its length and across its beam (the hydrostatics' cells).
pub const COLUMNS: [usize; 2] = [4, 2];

/// How many coordinates RK4 integrates.
pub const COUNT: usize = 26 + 2 * MAX_PAIRS + 2;

/// The integrated coordinates (one glider's, or a pack's in lanes).
pub type Coordinates<T = f64> = SVector<T, COUNT>;

/// The float's position, inertial NED (m).
pub const FLOAT_POSITION: usize = 0;
/// The float's attitude quaternion, w x y z.
pub const FLOAT_ATTITUDE: usize = 3;
/// The float's linear velocity, its body frame (m/s).
pub const FLOAT_VELOCITY: usize = 7;
/// The float's angular velocity, its body frame (rad/s).
pub const FLOAT_RATE: usize = 10;
/// The sub's position (its centre of gravity), inertial NED (m).
pub const SUB_POSITION: usize = 13;
/// The sub's attitude quaternion, w x y z.
pub const SUB_ATTITUDE: usize = 16;
/// The sub's linear velocity, its body frame (m/s).
pub const SUB_VELOCITY: usize = 20;
/// The sub's angular velocity, its body frame (rad/s).
pub const SUB_RATE: usize = 23;
/// The wing pairs' angles relative to the sub, nose up positive (rad).
pub const WING_ANGLES: usize = 26;
/// Their rates (rad/s).
pub const WING_RATES: usize = 26 + MAX_PAIRS;
/// The thruster's thrust (N), lagging its command.
pub const THRUST: usize = 26 + 2 * MAX_PAIRS;
/// The thruster's ideal electrical energy (J).
pub const THRUSTER_ENERGY: usize = THRUST + 1;

/// Where the derivative reads the water (docs/model.md §9, "Reading the water").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WaterSampling {
    /// At every point that needs it: the float's eight columns and its centre, the sub's
    /// centre, each wing pair, the rudder and the umbilical's middle (18 samples a stage).
    #[default]
    Points,
    /// Summed once a physics step near the float, the umbilical's middle and the sub
    /// ([`crate::sea::LocalFlow`]) and expanded: the columns' heights from the surface's
    /// height, slope and curvature above the float's centre, the wings' and the rudder's water
    /// from the velocity and its gradient at the sub's centre, each RK4 stage's time from
    /// the sums' rates (3 sums a step instead of 72).
    Local,
}

impl WaterSampling {
    /// Every sampling's name.
    pub const NAMES: [&'static str; 2] = ["points", "local"];

    /// The sampling called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "points" => Some(WaterSampling::Points),
            "local" => Some(WaterSampling::Local),
            _ => None,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            WaterSampling::Points => "points",
            WaterSampling::Local => "local",
        }
    }
}

/// The actuators through one physics step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuators<T: Lane = f64> {
    /// The stop angles of the fore and the aft half of the wing pairs (rad).
    pub limits: [T; 2],
    /// The thrust command (N).
    pub thrust_cmd: T,
    /// The rudder deflection (rad), positive turning the sub's nose to starboard.
    pub rudder: T,
}

/// A rigid body's diagonal generalized inertia at its centre of gravity, body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyInertia {
    /// Mass plus added mass per axis (kg).
    pub linear: Vector3<f64>,
    /// Rotational inertia plus added inertia per axis (kg m²).
    pub rotational: Vector3<f64>,
    /// The added mass alone per axis (kg).
    pub added: Vector3<f64>,
}

/// The tethered glider's derived physics: everything the derivative needs, computed once.
#[derive(Debug, Clone)]
pub struct Physics {
    /// The parameters it is made from.
    pub params: TetheredParams,
    /// The float's inertia.
    pub float: BodyInertia,
    /// The sub's inertia (its wing pairs' masses in it, their pitch inertia apart).
    pub sub: BodyInertia,
    /// The float's columns: bottom centres (body, m) and each one's waterplane area (m²).
    pub columns: [Vector3<f64>; COLUMNS[0] * COLUMNS[1]],
    /// One column's area (m²).
    pub column_area: f64,
    /// The float's hull depth (m), a column's longest wetted length.
    pub column_height: f64,
    /// The float's displaced volume in equilibrium (m³), on which the water's horizontal
    /// acceleration acts (Froude–Krylov).
    pub float_volume: f64,
    /// The sub's volume (m³).
    pub sub_volume: f64,
    /// The umbilical's attachment under the float (float body, m).
    pub float_attachment: Vector3<f64>,
    /// Its attachment on the sub (sub body, m).
    pub sub_attachment: Vector3<f64>,
    /// The wing pairs' hinges (sub body, m).
    pub hinges: [Vector3<f64>; MAX_PAIRS],
    /// Active pairs.
    pub pairs: usize,
    /// The hinge law: friction and the stops (the paper's joint law).
    pub joint: JointModel,
    /// Where the derivative reads the water.
    pub water: WaterSampling,
}

impl Physics {
    /// Derived from validated parameters.
    pub fn new(p: &TetheredParams) -> Self {
        let (l, b, h) = (p.float_length, p.float_beam, p.float_height);
        let box_inertia = |m: f64, a: f64, b: f64| m * (a * a + b * b) / 12.0;
        let float_rigid = Vector3::new(
            box_inertia(p.float_mass, b, h),
            box_inertia(p.float_mass, l, h),
            box_inertia(p.float_mass, l, b),
        );
        let float_added =
            Vector3::new(p.float_added_surge, p.float_added_sway, p.float_added_heave);
        let float = BodyInertia {
            linear: Vector3::repeat(p.float_mass) + float_added,
            rotational: float_rigid * (1.0 + p.float_added_inertia),
            added: float_added,
        };
        let sub_added = Vector3::new(p.sub_added_surge, p.sub_added_sway, p.sub_added_heave);
        let pitch = p.sub_mass * p.sub_length * p.sub_length / 12.0;
        let roll = p.sub_mass * p.sub_roll_radius * p.sub_roll_radius;
        let sub = BodyInertia {
            linear: Vector3::repeat(p.sub_mass) + sub_added,
            rotational: Vector3::new(roll, pitch, pitch + roll),
            added: sub_added,
        };
        let [nx, ny] = COLUMNS;
        let columns = std::array::from_fn(|k| {
            let (i, j) = (k / ny, k % ny);
            Vector3::new(
                l * ((i as f64 + 0.5) / nx as f64 - 0.5),
                b * ((j as f64 + 0.5) / ny as f64 - 0.5),
                0.5 * h,
            )
        });
        let carried = p.float_mass * p.gravity + p.sub_net_weight + p.tether_wet_weight();
        let pairs = p.wing_pairs as usize;
        // The pairs spread evenly over 80 % of the sub's length, the first foremost.
        let hinges = std::array::from_fn(|i| {
            let x = if pairs > 1 {
                0.4 * p.sub_length * (1.0 - 2.0 * i as f64 / (pairs - 1) as f64)
            } else {
                0.0
            };
            Vector3::new(x, 0.0, 0.0)
        });
        Physics {
            params: *p,
            float,
            sub,
            columns,
            column_area: l * b / (nx * ny) as f64,
            column_height: h,
            float_volume: carried / (p.water_density * p.gravity),
            sub_volume: (p.sub_mass * p.gravity - p.sub_net_weight) / (p.water_density * p.gravity),
            float_attachment: Vector3::new(0.0, 0.0, 0.5 * h),
            sub_attachment: Vector3::new(0.0, 0.0, -0.1),
            hinges,
            pairs,
            joint: JointModel {
                friction: p.wing_friction,
                limit: p.wing_limit,
                limit_max: p.wing_limit_max,
                limit_rate: p.wing_limit_rate,
                stop_stiffness: p.wing_stop_stiffness,
                stop_damping: p.wing_stop_damping,
                stop_transition: p.wing_stop_transition,
            },
            water: WaterSampling::Points,
        }
    }

    /// The stop group of pair `i`: the fore half 0, the aft half 1.
    #[inline(always)]
    pub fn group(&self, i: usize) -> usize {
        usize::from(2 * i >= self.pairs)
    }
}

/// What the derivative also reports: the umbilical's tension and what the float's and the
/// sub's forces are made of (for the checks and the figures).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outputs<T: Lane = f64> {
    /// The umbilical's tension (N), never negative.
    pub tension: T,
    /// Its stretch beyond its unstretched length (m; negative when slack).
    pub stretch: T,
    /// The wing pairs' hydrodynamic force along the sub's x axis (N).
    pub wing_thrust: T,
}

impl<T: Lane> Select<T> for Outputs<T> {
    #[inline(always)]
    fn select(m: T::Mask, a: Self, b: Self) -> Self {
        Outputs {
            tension: T::select(m, a.tension, b.tension),
            stretch: T::select(m, a.stretch, b.stretch),
            wing_thrust: T::select(m, a.wing_thrust, b.wing_thrust),
        }
    }
}

/// A unit quaternion's rotation matrix (body to inertial) from its coordinates.
#[inline(always)]
pub(crate) fn rotation(y: &Coordinates, at: usize) -> (Quaternion<f64>, Matrix3<f64>) {
    let q = Quaternion::new(y[at], y[at + 1], y[at + 2], y[at + 3]);
    let r = UnitQuaternion::from_quaternion(q)
        .to_rotation_matrix()
        .into_inner();
    (q, r)
}

/// The rotation matrix of the attitude at `at` of `y` and the quaternion's norm, in lanes:
/// nalgebra's `UnitQuaternion::from_quaternion(q).to_rotation_matrix()` operation by
/// operation (n = √(0 + ((i² + k²) + (j² + w²))), each coordinate divided by n, then
/// ww + ii − jj − kk, 2ij − 2wk, …), so that one lane has the bits of [`rotation`].
#[inline(always)]
pub(crate) fn rotation_lanes<T: Lane>(y: &Coordinates<T>, at: usize) -> (Matrix3<T>, T) {
    let (w, i, j, k) = (y[at], y[at + 1], y[at + 2], y[at + 3]);
    let n = (T::zero() + ((i * i + k * k) + (j * j + w * w))).sqrt();
    let (w, i, j, k) = (w / n, i / n, j / n, k / n);
    let two = T::splat(2.0);
    let (ww, ii, jj, kk) = (w * w, i * i, j * j, k * k);
    let (ij, wk, wj) = (i * j * two, w * k * two, w * j * two);
    let (ik, jk, wi) = (i * k * two, j * k * two, w * i * two);
    let r = Matrix3::new(
        ww + ii - jj - kk,
        ij - wk,
        wj + ik,
        wk + ij,
        ww - ii + jj - kk,
        jk - wi,
        ik - wj,
        wi + jk,
        ww - ii - jj + kk,
    );
    (r, n)
}

#[inline(always)]
pub(crate) fn v3<T: Lane>(y: &Coordinates<T>, at: usize) -> Vector3<T> {
    Vector3::new(y[at], y[at + 1], y[at + 2])
}

#[inline(always)]
fn put<T: Lane>(y: &mut Coordinates<T>, at: usize, v: &Vector3<T>) {
    y[at] = v.x;
    y[at + 1] = v.y;
    y[at + 2] = v.z;
}

/// A parameter vector in every lane.
#[inline(always)]
pub(crate) fn splat3<T: Lane>(v: &Vector3<f64>) -> Vector3<T> {
    Vector3::new(T::splat(v.x), T::splat(v.y), T::splat(v.z))
}

/// |v|, as nalgebra's `norm` computes it (√(0 + ((x² + y²) + z²)); the zero adds nothing to a
/// sum of squares).
#[inline(always)]
pub(crate) fn norm<T: Lane>(v: &Vector3<T>) -> T {
    dot(v, v).sqrt()
}

/// q̇ = q ⊗ (0, ω) / 2, as nalgebra's quaternion product writes it (coordinates i, j, k, w).
#[inline(always)]
fn quaternion_rate<T: Lane>(
    dy: &mut Coordinates<T>,
    y: &Coordinates<T>,
    at: usize,
    w: &Vector3<T>,
) {
    let (a0, a1, a2, a3) = (y[at + 1], y[at + 2], y[at + 3], y[at]);
    let (b0, b1, b2, b3) = (w.x, w.y, w.z, T::zero());
    let half = T::splat(0.5);
    dy[at] = (a3 * b3 - a0 * b0 - a1 * b1 - a2 * b2) * half;
    dy[at + 1] = (a3 * b0 + a0 * b3 + a1 * b2 - a2 * b1) * half;
    dy[at + 2] = (a3 * b1 - a0 * b2 + a1 * b3 + a2 * b0) * half;
    dy[at + 3] = (a3 * b2 + a0 * b1 - a1 * b0 + a2 * b3) * half;
}

/// The platform's sin and cos, lane by lane (the tethered glider's wings and rudder turn
/// with the platform's `f64::sin_cos`; the irregular sea's sum has its own).
#[inline(always)]
fn platform_sin_cos<T: Lane>(x: T) -> (T, T) {
    T::from_lane_pairs(
        #[inline(always)]
        |l| x.lane(l).sin_cos(),
    )
}

/// The force of the water flowing at `flow` (plate axes: chord x, normal z; the spanwise part
/// ignored) on a plate of area `area`: lift C_L = C_Lα sin α cos α normal to the flow, drag
/// C_D = C_D0 + C_D90 sin² α along it, α = atan2(u_z, −u_x) as the paper's foils measure it
/// (§4). At small α the lift is C_Lα α and the drag C_D0 + C_D90 α², a low-aspect-ratio
/// wing's induced drag; at 90° the plate's broadside drag; no sudden stall. Zero in still
/// water (|u|² < 10⁻²⁴) and on a plate of no area.
#[inline(always)]
pub fn plate_force<T: Lane>(p: &TetheredParams, flow: &Vector3<T>, area: f64) -> Vector3<T> {
    let zero = Vector3::new(T::zero(), T::zero(), T::zero());
    let (vx, vz) = (flow.x, flow.z);
    let speed2 = vx * vx + vz * vz;
    let still = speed2.lt(T::splat(1e-24));
    if area == 0.0 || T::all(still) {
        return zero;
    }
    let speed = speed2.sqrt();
    let (s, c) = (vz / speed, -vx / speed); // sin α, cos α
    let cl = T::splat(p.wing_lift_slope) * s * c;
    let cd = T::splat(p.wing_drag_zero) + T::splat(p.wing_drag_normal) * s * s;
    let q = T::splat(0.5 * p.water_density * area) * speed;
    let f = Vector3::new(q * (cd * vx + cl * vz), T::zero(), q * (cd * vz - cl * vx));
    Select::select(still, zero, f)
}

/// Quadratic drag ½ρ (C_D A) |u| u on one axis's relative velocity `u`.
#[inline(always)]
fn drag<T: Lane>(rho: f64, area: f64, u: T) -> T {
    T::splat(-0.5 * rho * area) * u.abs() * u
}

/// What the derivative reads of the water: the sample at a point ([`WaterSampling::Points`]),
/// or the local flow near it and the velocity at the umbilical's middle
/// ([`WaterSampling::Local`]). Any [`Water`] reads it so through [`Through`]; the lane
/// kernel's water is the three local flows of each lane's step
/// (`water::NearWaterPack`).
pub trait TetheredWater<T: Lane> {
    /// The height, velocity and acceleration at `p` and `t`.
    fn flow(&self, p: &Vector3<T>, t: T) -> FlowSample<T>;
    /// The local flow near `p` at `t`.
    fn local(&self, p: &Vector3<T>, t: T) -> LocalFlow<T>;
    /// The water's velocity at `p` and `t` as the local reading gives it.
    fn velocity(&self, p: &Vector3<T>, t: T) -> Vector3<T>;
}

/// A [`Water`] as the derivative reads it.
#[derive(Debug, Clone, Copy)]
pub struct Through<'a, W>(pub &'a W);

impl<T: Lane, W: Water<T>> TetheredWater<T> for Through<'_, W> {
    #[inline(always)]
    fn flow(&self, p: &Vector3<T>, t: T) -> FlowSample<T> {
        self.0.sample_flow(p, t)
    }
    #[inline(always)]
    fn local(&self, p: &Vector3<T>, t: T) -> LocalFlow<T> {
        self.0.local_flow(p, t)
    }
    #[inline(always)]
    fn velocity(&self, p: &Vector3<T>, t: T) -> Vector3<T> {
        self.0.sample(p, t).velocity
    }
}

/// The zero vector.
#[inline(always)]
fn zero3<T: Lane>() -> Vector3<T> {
    Vector3::new(T::zero(), T::zero(), T::zero())
}

/// (0, 0, v) in every lane.
#[inline(always)]
fn down<T: Lane>(v: f64) -> Vector3<T> {
    Vector3::new(T::zero(), T::zero(), T::splat(v))
}

/// The water's velocity at the point `d` of the sub (sub body, m from its centre `ps`, its
/// rotation `rs`), inertial: from the local flow `near` where there is one.
#[inline(always)]
fn water_on_sub<T: Lane, W: TetheredWater<T>>(
    sea: &W,
    rs: &Matrix3<T>,
    ps: &Vector3<T>,
    near: Option<&LocalFlow<T>>,
    t: T,
    d: &Vector3<T>,
) -> Vector3<T> {
    let offset = mat_vec(rs, d);
    match near {
        Some(w) => w.velocity_at(&offset),
        None => sea.flow(&(ps + offset), t).velocity,
    }
}

/// A zero derivative and zero outputs (where a quaternion is degenerate).
#[inline(always)]
fn nothing<T: Lane>() -> (Coordinates<T>, Outputs<T>) {
    let out = Outputs {
        tension: T::zero(),
        stretch: T::zero(),
        wing_thrust: T::zero(),
    };
    (crate::simd::zeros::<T, COUNT, 1>(), out)
}

/// The hinge law in every lane.
#[inline(always)]
fn joint_lanes<T: Lane>(j: &JointModel) -> JointModel<T> {
    JointModel {
        friction: T::splat(j.friction),
        limit: T::splat(j.limit),
        limit_max: T::splat(j.limit_max),
        limit_rate: T::splat(j.limit_rate),
        stop_stiffness: T::splat(j.stop_stiffness),
        stop_damping: T::splat(j.stop_damping),
        stop_transition: T::splat(j.stop_transition),
    }
}

/// ẏ at (t, y) with the actuators held, and the outputs, for one glider (`f64`) or a pack
/// of them in lanes (every lane the bits of its own scalar derivative). Invalid (false, and
/// ẏ zero) where a quaternion is degenerate; when every lane's is, nothing else is computed.
#[inline(always)]
pub fn derivative<T: Lane, W: TetheredWater<T>>(
    ph: &Physics,
    sea: &W,
    t: T,
    y: &Coordinates<T>,
    a: &Actuators<T>,
) -> (Coordinates<T>, T::Mask, Outputs<T>) {
    let p = &ph.params;
    let (rho, g) = (p.water_density, p.gravity);
    let c = T::splat;
    let (rf, qf_norm) = rotation_lanes(y, FLOAT_ATTITUDE);
    let (rs, qs_norm) = rotation_lanes(y, SUB_ATTITUDE);
    let valid = qf_norm.gt(c(0.5)) & qs_norm.gt(c(0.5));
    if !T::any(valid) {
        let (dy, out) = nothing::<T>();
        return (dy, valid, out);
    }
    let (pf, vf, wf) = (
        v3(y, FLOAT_POSITION),
        v3(y, FLOAT_VELOCITY),
        v3(y, FLOAT_RATE),
    );
    let (ps, vs, ws) = (v3(y, SUB_POSITION), v3(y, SUB_VELOCITY), v3(y, SUB_RATE));

    // The float: gravity, its columns' buoyancy over the local surface, the water's flow.
    let local = ph.water == WaterSampling::Local;
    let near_float = if local { Some(sea.local(&pf, t)) } else { None };
    let mut ff = tr_mul(&rf, &down::<T>(p.float_mass * g));
    let mut mf = zero3::<T>();
    for col in &ph.columns {
        let col = splat3::<T>(col);
        let at = pf + mat_vec(&rf, &col);
        let surface = match &near_float {
            Some(w) => w.height_at(&(at - pf)),
            None => sea.flow(&at, t).height,
        };
        let depth = at.z - surface;
        let wet = depth.clamp(T::zero(), c(ph.column_height));
        let up = tr_mul(
            &rf,
            &Vector3::new(T::zero(), T::zero(), c(-rho * g * ph.column_area) * wet),
        );
        ff += up;
        mf += cross(&col, &up);
    }
    let flow = match &near_float {
        Some(w) => w.flow,
        None => sea.flow(&pf, t),
    };
    let relative = vf - tr_mul(&rf, &flow.velocity);
    let accel = tr_mul(&rf, &flow.acceleration);
    ff += Vector3::new(
        drag(rho, p.float_surge_drag, relative.x),
        drag(rho, p.float_sway_drag, relative.y),
        c(-p.float_heave_damping) * relative.z,
    );
    // The water's acceleration: its pressure gradient on the displaced volume (across the
    // float; the vertical part is in the columns' buoyancy over the local surface) and the
    // added mass moving with it.
    let fk = rho * ph.float_volume;
    ff += Vector3::new(
        c(fk + ph.float.added.x) * accel.x,
        c(fk + ph.float.added.y) * accel.y,
        c(ph.float.added.z) * accel.z,
    );
    mf -= scaled(&wf, c(p.float_rotational_damping));

    // The sub: weight, buoyancy above its centre, the water at its depth.
    let mut fs = tr_mul(&rs, &down::<T>(p.sub_mass * g));
    let buoyancy = tr_mul(&rs, &down::<T>(-rho * g * ph.sub_volume));
    fs += buoyancy;
    let mut ms = cross(&down::<T>(-p.sub_buoyancy_height), &buoyancy);
    let near_sub = if local { Some(sea.local(&ps, t)) } else { None };
    // The water's velocity at a point of the sub (sub body, m from its centre), inertial.
    let flow = match &near_sub {
        Some(w) => w.flow,
        None => sea.flow(&ps, t),
    };
    let relative = vs - tr_mul(&rs, &flow.velocity);
    let accel = tr_mul(&rs, &flow.acceleration);
    fs += Vector3::new(
        drag(rho, p.sub_surge_drag, relative.x),
        drag(rho, p.sub_sway_drag, relative.y),
        drag(rho, p.sub_heave_drag, relative.z),
    );
    let fk = rho * ph.sub_volume;
    fs += splat3::<T>(&(ph.sub.added + Vector3::repeat(fk))).component_mul(&accel);
    ms -= scaled(&ws, c(p.sub_rotational_damping));

    // The wing pairs: each a plate pitching about its hinge (sub y axis).
    let joint = joint_lanes::<T>(&ph.joint);
    let mut hinge_torques = [T::zero(); MAX_PAIRS];
    let mut wing_thrust = T::zero();
    for i in 0..ph.pairs {
        let (theta, rate) = (y[WING_ANGLES + i], y[WING_RATES + i]);
        let (s, co) = platform_sin_cos(theta);
        let (z, one) = (T::zero(), T::one());
        // Wing axes to sub axes: a rotation by θ about y (nose up for θ > 0 in FRD: x
        // toward −z).
        let to_sub = Matrix3::new(co, z, s, z, one, z, -s, z, co);
        let arm = mat_vec(&to_sub, &Vector3::new(c(-p.wing_pivot), z, z));
        let hinge = splat3::<T>(&ph.hinges[i]);
        let centre = hinge + arm;
        let omega = ws + Vector3::new(z, rate, z);
        let moving = vs + cross(&ws, &hinge) + cross(&omega, &arm);
        let water = tr_mul(
            &rs,
            &water_on_sub(sea, &rs, &ps, near_sub.as_ref(), t, &centre),
        );
        let onto = tr_mul(&to_sub, &(water - moving));
        let force = mat_vec(&to_sub, &plate_force(p, &onto, p.wing_area));
        fs += force;
        ms += cross(&centre, &force);
        wing_thrust += force.x;
        let limit = a.limits[ph.group(i)];
        hinge_torques[i] = cross(&arm, &force).y + joint_torque(&joint, rate, limit, theta)
            - c(p.wing_spring) * theta;
    }

    // The rudder: a vertical plate behind the sub, its chord turned by −δ about z (a
    // positive δ puts its trailing edge to starboard: the water pushes the stern to port
    // and the sub's nose turns to starboard, as the paper's rudder and the autopilot's
    // sign have it).
    if p.rudder_area > 0.0 {
        let at = Vector3::new(c(-p.rudder_arm), T::zero(), T::zero());
        let water = tr_mul(&rs, &water_on_sub(sea, &rs, &ps, near_sub.as_ref(), t, &at));
        let onto_body = water - (vs + cross(&ws, &at));
        let (s, co) = platform_sin_cos(-a.rudder);
        // Body to rudder axes (about z by δ), then the plate's chord plane x–y as the
        // foil's x–z.
        let lx = co * onto_body.x + s * onto_body.y;
        let ly = -s * onto_body.x + co * onto_body.y;
        let f = plate_force(p, &Vector3::new(lx, T::zero(), ly), p.rudder_area);
        let (fx, fy) = (f.x, f.z);
        let force = Vector3::new(co * fx - s * fy, s * fx + co * fy, T::zero());
        fs += force;
        ms += cross(&at, &force);
    }

    // The thruster, on the sub's axis.
    let thrust = y[THRUST];
    fs.x += thrust;

    // The umbilical: elastic, tension only, damped while taut; its weight and its drag
    // shared by its ends.
    let (f_att, s_att) = (
        splat3::<T>(&ph.float_attachment),
        splat3::<T>(&ph.sub_attachment),
    );
    let (fa, sa) = (pf + mat_vec(&rf, &f_att), ps + mat_vec(&rs, &s_att));
    let fa_velocity = mat_vec(&rf, &(vf + cross(&wf, &f_att)));
    let sa_velocity = mat_vec(&rs, &(vs + cross(&ws, &s_att)));
    let span = sa - fa;
    let length = norm(&span);
    let along = Select::select(
        length.gt(T::zero()),
        Vector3::new(span.x / length, span.y / length, span.z / length),
        down::<T>(1.0),
    );
    let stretch = length - c(p.tether_length);
    let rate = dot(&along, &(sa_velocity - fa_velocity));
    let tension = T::select(
        stretch.gt(T::zero()),
        (c(p.tether_stiffness) * stretch + c(p.tether_damping) * rate).max(T::zero()),
        T::zero(),
    );
    let mid = scaled(&(fa + sa), c(0.5));
    let at_mid = if local {
        sea.velocity(&mid, t)
    } else {
        sea.flow(&mid, t).velocity
    };
    let water = at_mid - scaled(&(fa_velocity + sa_velocity), c(0.5));
    let normal = water - scaled(&along, dot(&along, &water));
    let cable_drag = scaled(
        &normal,
        c(0.5 * rho * p.tether_drag * p.tether_diameter) * length * norm(&normal),
    );
    let half_weight = down::<T>(0.5 * p.tether_wet_weight());
    let on_float = scaled(&along, tension) + scaled(&cable_drag, c(0.5)) + half_weight;
    let on_sub = scaled(&-along, tension) + scaled(&cable_drag, c(0.5)) + half_weight;
    let on_float_body = tr_mul(&rf, &on_float);
    let on_sub_body = tr_mul(&rs, &on_sub);
    ff += on_float_body;
    mf += cross(&f_att, &on_float_body);
    fs += on_sub_body;
    ms += cross(&s_att, &on_sub_body);

    // Kirchhoff's equations for each body: M v̇ = F − ω × (M v), I ω̇ = τ − ω × h − v × (M v).
    let (f_linear, f_rotational) = (
        splat3::<T>(&ph.float.linear),
        splat3::<T>(&ph.float.rotational),
    );
    let momentum = f_linear.component_mul(&vf);
    let spin = f_rotational.component_mul(&wf);
    let vf_dot = (ff - cross(&wf, &momentum)).component_div(&f_linear);
    let wf_dot = (mf - cross(&wf, &spin) - cross(&vf, &momentum)).component_div(&f_rotational);

    // The sub's angular momentum holds its wing pairs' pitch: h = I ω + e_y Σ J (ω_y + θ̇).
    let inertia = c(p.wing_inertia);
    let mut wing_spin = T::zero();
    let mut hinge_sum = T::zero();
    for (i, torque) in hinge_torques.iter().enumerate().take(ph.pairs) {
        wing_spin += inertia * (ws.y + y[WING_RATES + i]);
        hinge_sum += *torque;
    }
    let (s_linear, s_rotational) = (splat3::<T>(&ph.sub.linear), splat3::<T>(&ph.sub.rotational));
    let momentum = s_linear.component_mul(&vs);
    let spin = s_rotational.component_mul(&ws) + Vector3::new(T::zero(), wing_spin, T::zero());
    let vs_dot = (fs - cross(&ws, &momentum)).component_div(&s_linear);
    let mut net = ms - cross(&ws, &spin) - cross(&vs, &momentum);
    net.y -= hinge_sum;
    let ws_dot = net.component_div(&s_rotational);

    let mut dy = crate::simd::zeros::<T, COUNT, 1>();
    put(&mut dy, FLOAT_POSITION, &mat_vec(&rf, &vf));
    quaternion_rate(&mut dy, y, FLOAT_ATTITUDE, &wf);
    put(&mut dy, FLOAT_VELOCITY, &vf_dot);
    put(&mut dy, FLOAT_RATE, &wf_dot);
    put(&mut dy, SUB_POSITION, &mat_vec(&rs, &vs));
    quaternion_rate(&mut dy, y, SUB_ATTITUDE, &ws);
    put(&mut dy, SUB_VELOCITY, &vs_dot);
    put(&mut dy, SUB_RATE, &ws_dot);
    for i in 0..ph.pairs {
        dy[WING_ANGLES + i] = y[WING_RATES + i];
        dy[WING_RATES + i] = hinge_torques[i] / inertia - ws_dot.y;
    }
    dy[THRUST] = (a.thrust_cmd - thrust) / c(p.thrust_time_constant);
    let disk = (2.0 * rho * p.thrust_disk_area).sqrt();
    dy[THRUSTER_ENERGY] = thrust.abs().map(
        #[inline(always)]
        |v| v.powf(1.5),
    ) / c(disk);
    let out = Outputs {
        tension,
        stretch,
        wing_thrust,
    };
    if T::all(valid) {
        return (dy, valid, out);
    }
    let (zero, no_out) = nothing::<T>();
    (
        Select::select(valid, dy, zero),
        valid,
        Select::select(valid, out, no_out),
    )
}

/// The total mechanical energy of `y` in calm water (J): both bodies' kinetic energy with
/// their added mass, the wing pairs' pitch, gravity and buoyancy (the columns' potential
/// over a flat surface at z = 0), the umbilical's and the springs' strain energy. It is
/// what the equations conserve with every damping off and the stops not reached.
pub fn calm_energy(ph: &Physics, y: &Coordinates) -> f64 {
    let p = &ph.params;
    let (rho, g) = (p.water_density, p.gravity);
    let (_, rf) = rotation(y, FLOAT_ATTITUDE);
    let (_, rs) = rotation(y, SUB_ATTITUDE);
    let (pf, vf, wf) = (
        v3(y, FLOAT_POSITION),
        v3(y, FLOAT_VELOCITY),
        v3(y, FLOAT_RATE),
    );
    let (ps, vs, ws) = (v3(y, SUB_POSITION), v3(y, SUB_VELOCITY), v3(y, SUB_RATE));
    let kinetic = |i: &BodyInertia, v: &Vector3<f64>, w: &Vector3<f64>| {
        0.5 * (i.linear.component_mul(v).dot(v) + i.rotational.component_mul(w).dot(w))
    };
    let mut e = kinetic(&ph.float, &vf, &wf) + kinetic(&ph.sub, &vs, &ws);
    for i in 0..ph.pairs {
        let spin = ws.y + y[WING_RATES + i];
        let theta = y[WING_ANGLES + i];
        e += 0.5 * p.wing_inertia * spin * spin + 0.5 * p.wing_spring * theta * theta;
    }
    e -= p.float_mass * g * pf.z;
    let h = ph.column_height;
    for c in &ph.columns {
        let d = (pf + rf * c).z;
        let wet = if d <= 0.0 {
            0.0
        } else if d <= h {
            0.5 * d * d
        } else {
            0.5 * h * h + h * (d - h)
        };
        e += rho * g * ph.column_area * wet;
    }
    e -= p.sub_mass * g * ps.z;
    e += rho * g * ph.sub_volume * (ps + rs * Vector3::new(0.0, 0.0, -p.sub_buoyancy_height)).z;
    let fa = pf + rf * ph.float_attachment;
    let sa = ps + rs * ph.sub_attachment;
    let stretch = (sa - fa).norm() - p.tether_length;
    if stretch > 0.0 {
        e += 0.5 * p.tether_stiffness * stretch * stretch;
    }
    e -= 0.5 * p.tether_wet_weight() * (fa.z + sa.z);
    e
}
