//! The tethered glider's equations (docs/model.md §8): two rigid bodies in Kirchhoff's form
//! (body-frame velocities, a diagonal generalized inertia with the added mass at the centre
//! of gravity), the sub's wing pairs as hinged plates on torsion springs between actuated
//! stops, and an elastic, tension-only umbilical between them.

use nalgebra::{Matrix3, Quaternion, SVector, UnitQuaternion, Vector3};

use crate::loads::joint_torque;
use crate::model::JointModel;
use crate::sea::Water;

use super::params::TetheredParams;

/// Wing pairs the coordinates hold room for; `wing.pairs` of them are active.
pub const MAX_PAIRS: usize = 6;
/// Float columns along its length and across its beam (the hydrostatics' cells).
pub const COLUMNS: [usize; 2] = [4, 2];

/// How many coordinates RK4 integrates.
pub const COUNT: usize = 26 + 2 * MAX_PAIRS + 2;

/// The integrated coordinates.
pub type Coordinates = SVector<f64, COUNT>;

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
pub struct Actuators {
    /// The stop angles of the fore and the aft half of the wing pairs (rad).
    pub limits: [f64; 2],
    /// The thrust command (N).
    pub thrust_cmd: f64,
    /// The rudder deflection (rad), positive turning the sub's nose to starboard.
    pub rudder: f64,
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
pub struct Outputs {
    /// The umbilical's tension (N), never negative.
    pub tension: f64,
    /// Its stretch beyond its unstretched length (m; negative when slack).
    pub stretch: f64,
    /// The wing pairs' hydrodynamic force along the sub's x axis (N).
    pub wing_thrust: f64,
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

#[inline(always)]
pub(crate) fn v3(y: &Coordinates, at: usize) -> Vector3<f64> {
    Vector3::new(y[at], y[at + 1], y[at + 2])
}

#[inline(always)]
fn put(y: &mut Coordinates, at: usize, v: &Vector3<f64>) {
    y[at] = v.x;
    y[at + 1] = v.y;
    y[at + 2] = v.z;
}

/// q̇ = q ⊗ (0, ω) / 2.
#[inline(always)]
fn quaternion_rate(y: &mut Coordinates, at: usize, q: &Quaternion<f64>, w: &Vector3<f64>) {
    let rate = q * Quaternion::new(0.0, w.x, w.y, w.z) * 0.5;
    y[at] = rate.w;
    y[at + 1] = rate.i;
    y[at + 2] = rate.j;
    y[at + 3] = rate.k;
}

/// The force of the water flowing at `flow` (plate axes: chord x, normal z; the spanwise part
/// ignored) on a plate of area `area`: lift C_L = C_Lα sin α cos α normal to the flow, drag
/// C_D = C_D0 + C_D90 sin² α along it, α = atan2(u_z, −u_x) as the paper's foils measure it
/// (§4). At small α the lift is C_Lα α and the drag C_D0 + C_D90 α², a low-aspect-ratio
/// wing's induced drag; at 90° the plate's broadside drag; no sudden stall.
#[inline(always)]
pub fn plate_force(p: &TetheredParams, flow: &Vector3<f64>, area: f64) -> Vector3<f64> {
    let (vx, vz) = (flow.x, flow.z);
    let speed2 = vx * vx + vz * vz;
    if speed2 < 1e-24 || area == 0.0 {
        return Vector3::zeros();
    }
    let speed = speed2.sqrt();
    let (s, c) = (vz / speed, -vx / speed); // sin α, cos α
    let cl = p.wing_lift_slope * s * c;
    let cd = p.wing_drag_zero + p.wing_drag_normal * s * s;
    let q = 0.5 * p.water_density * area * speed;
    Vector3::new(q * (cd * vx + cl * vz), 0.0, q * (cd * vz - cl * vx))
}

/// The umbilical's ends (inertial NED, m): its attachments under the float and on the sub.
#[inline]
pub(crate) fn tether_ends(ph: &Physics, y: &Coordinates) -> (Vector3<f64>, Vector3<f64>) {
    let (_, rf) = rotation(y, FLOAT_ATTITUDE);
    let (_, rs) = rotation(y, SUB_ATTITUDE);
    (
        v3(y, FLOAT_POSITION) + rf * ph.float_attachment,
        v3(y, SUB_POSITION) + rs * ph.sub_attachment,
    )
}

/// Quadratic drag ½ρ (C_D A) |u| u on one axis's relative velocity `u`.
#[inline(always)]
fn drag(rho: f64, area: f64, u: f64) -> f64 {
    -0.5 * rho * area * u.abs() * u
}

/// ẏ at (t, y) with the actuators held, and the outputs. Invalid (false) where a quaternion
/// is degenerate.
pub fn derivative<W: Water<f64>>(
    ph: &Physics,
    sea: &W,
    t: f64,
    y: &Coordinates,
    a: &Actuators,
) -> (Coordinates, bool, Outputs) {
    let p = &ph.params;
    let (rho, g) = (p.water_density, p.gravity);
    let mut dy = Coordinates::zeros();
    let (qf, rf) = rotation(y, FLOAT_ATTITUDE);
    let (qs, rs) = rotation(y, SUB_ATTITUDE);
    if !(qf.norm() > 0.5 && qs.norm() > 0.5) {
        return (dy, false, Outputs::default());
    }
    let (pf, vf, wf) = (
        v3(y, FLOAT_POSITION),
        v3(y, FLOAT_VELOCITY),
        v3(y, FLOAT_RATE),
    );
    let (ps, vs, ws) = (v3(y, SUB_POSITION), v3(y, SUB_VELOCITY), v3(y, SUB_RATE));

    // The float: gravity, its columns' buoyancy over the local surface, the water's flow.
    let local = ph.water == WaterSampling::Local;
    let near_float = local.then(|| sea.local_flow(&pf, t));
    let mut ff = rf.transpose() * Vector3::new(0.0, 0.0, p.float_mass * g);
    let mut mf = Vector3::zeros();
    for c in &ph.columns {
        let at = pf + rf * c;
        let surface = match &near_float {
            Some(w) => w.height_at(&(at - pf)),
            None => sea.sample_flow(&at, t).height,
        };
        let depth = at.z - surface;
        let wet = depth.clamp(0.0, ph.column_height);
        let up = rf.transpose() * Vector3::new(0.0, 0.0, -rho * g * ph.column_area * wet);
        ff += up;
        mf += c.cross(&up);
    }
    let flow = near_float.map_or_else(|| sea.sample_flow(&pf, t), |w| w.flow);
    let relative = vf - rf.transpose() * flow.velocity;
    let accel = rf.transpose() * flow.acceleration;
    ff += Vector3::new(
        drag(rho, p.float_surge_drag, relative.x),
        drag(rho, p.float_sway_drag, relative.y),
        -p.float_heave_damping * relative.z,
    );
    // The water's acceleration: its pressure gradient on the displaced volume (across the
    // float; the vertical part is in the columns' buoyancy over the local surface) and the
    // added mass moving with it.
    let fk = rho * ph.float_volume;
    ff += Vector3::new(
        (fk + ph.float.added.x) * accel.x,
        (fk + ph.float.added.y) * accel.y,
        ph.float.added.z * accel.z,
    );
    mf -= wf * p.float_rotational_damping;

    // The sub: weight, buoyancy above its centre, the water at its depth.
    let mut fs = rs.transpose() * Vector3::new(0.0, 0.0, p.sub_mass * g);
    let buoyancy = rs.transpose() * Vector3::new(0.0, 0.0, -rho * g * ph.sub_volume);
    fs += buoyancy;
    let mut ms = Vector3::new(0.0, 0.0, -p.sub_buoyancy_height).cross(&buoyancy);
    let near_sub = local.then(|| sea.local_flow(&ps, t));
    // The water's velocity at a point of the sub (sub body, m from its centre), inertial.
    let water_on_sub = |d: &Vector3<f64>| {
        let offset = rs * d;
        match &near_sub {
            Some(w) => w.velocity_at(&offset),
            None => sea.sample_flow(&(ps + offset), t).velocity,
        }
    };
    let flow = near_sub.map_or_else(|| sea.sample_flow(&ps, t), |w| w.flow);
    let relative = vs - rs.transpose() * flow.velocity;
    let accel = rs.transpose() * flow.acceleration;
    fs += Vector3::new(
        drag(rho, p.sub_surge_drag, relative.x),
        drag(rho, p.sub_sway_drag, relative.y),
        drag(rho, p.sub_heave_drag, relative.z),
    );
    let fk = rho * ph.sub_volume;
    fs += (ph.sub.added + Vector3::repeat(fk)).component_mul(&accel);
    ms -= ws * p.sub_rotational_damping;

    // The wing pairs: each a plate pitching about its hinge (sub y axis).
    let mut hinge_torques = [0.0; MAX_PAIRS];
    let mut wing_thrust = 0.0;
    for i in 0..ph.pairs {
        let (theta, rate) = (y[WING_ANGLES + i], y[WING_RATES + i]);
        let (s, c) = theta.sin_cos();
        // Wing axes to sub axes: a rotation by θ about y (nose up for θ > 0 in FRD: x
        // toward −z).
        let to_sub = Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c);
        let arm = to_sub * Vector3::new(-p.wing_pivot, 0.0, 0.0);
        let centre = ph.hinges[i] + arm;
        let omega = ws + Vector3::new(0.0, rate, 0.0);
        let moving = vs + ws.cross(&ph.hinges[i]) + omega.cross(&arm);
        let water = rs.transpose() * water_on_sub(&centre);
        let onto = to_sub.transpose() * (water - moving);
        let force = to_sub * plate_force(p, &onto, p.wing_area);
        fs += force;
        ms += centre.cross(&force);
        wing_thrust += force.x;
        let limit = a.limits[ph.group(i)];
        hinge_torques[i] = arm.cross(&force).y + joint_torque(&ph.joint, rate, limit, theta)
            - p.wing_spring * theta;
    }

    // The rudder: a vertical plate behind the sub, its chord turned by −δ about z (a
    // positive δ puts its trailing edge to starboard: the water pushes the stern to port
    // and the sub's nose turns to starboard, as the paper's rudder and the autopilot's
    // sign have it).
    if p.rudder_area > 0.0 {
        let at = Vector3::new(-p.rudder_arm, 0.0, 0.0);
        let water = rs.transpose() * water_on_sub(&at);
        let onto_body = water - (vs + ws.cross(&at));
        let (s, c) = (-a.rudder).sin_cos();
        // Body to rudder axes (about z by δ), then the plate's chord plane x–y as the
        // foil's x–z.
        let local = Vector3::new(
            c * onto_body.x + s * onto_body.y,
            -s * onto_body.x + c * onto_body.y,
            0.0,
        );
        let f = plate_force(p, &Vector3::new(local.x, 0.0, local.y), p.rudder_area);
        let (fx, fy) = (f.x, f.z);
        let force = Vector3::new(c * fx - s * fy, s * fx + c * fy, 0.0);
        fs += force;
        ms += at.cross(&force);
    }

    // The thruster, on the sub's axis.
    let thrust = y[THRUST];
    fs.x += thrust;

    // The umbilical: elastic, tension only, damped while taut; its weight and its drag
    // shared by its ends.
    let (fa, sa) = (pf + rf * ph.float_attachment, ps + rs * ph.sub_attachment);
    let fa_velocity = rf * (vf + wf.cross(&ph.float_attachment));
    let sa_velocity = rs * (vs + ws.cross(&ph.sub_attachment));
    let span = sa - fa;
    let length = span.norm();
    let along = if length > 0.0 {
        span / length
    } else {
        Vector3::z()
    };
    let stretch = length - p.tether_length;
    let rate = along.dot(&(sa_velocity - fa_velocity));
    let tension = if stretch > 0.0 {
        (p.tether_stiffness * stretch + p.tether_damping * rate).max(0.0)
    } else {
        0.0
    };
    let mid = (fa + sa) * 0.5;
    let at_mid = if local {
        sea.sample(&mid, t).velocity
    } else {
        sea.sample_flow(&mid, t).velocity
    };
    let water = at_mid - (fa_velocity + sa_velocity) * 0.5;
    let normal = water - along * along.dot(&water);
    let cable_drag =
        normal * (0.5 * rho * p.tether_drag * p.tether_diameter * length * normal.norm());
    let half_weight = Vector3::new(0.0, 0.0, 0.5 * p.tether_wet_weight());
    let on_float = along * tension + cable_drag * 0.5 + half_weight;
    let on_sub = -along * tension + cable_drag * 0.5 + half_weight;
    let on_float_body = rf.transpose() * on_float;
    let on_sub_body = rs.transpose() * on_sub;
    ff += on_float_body;
    mf += ph.float_attachment.cross(&on_float_body);
    fs += on_sub_body;
    ms += ph.sub_attachment.cross(&on_sub_body);

    // Kirchhoff's equations for each body: M v̇ = F − ω × (M v), I ω̇ = τ − ω × h − v × (M v).
    let momentum = ph.float.linear.component_mul(&vf);
    let spin = ph.float.rotational.component_mul(&wf);
    let vf_dot = (ff - wf.cross(&momentum)).component_div(&ph.float.linear);
    let wf_dot = (mf - wf.cross(&spin) - vf.cross(&momentum)).component_div(&ph.float.rotational);

    // The sub's angular momentum holds its wing pairs' pitch: h = I ω + e_y Σ J (ω_y + θ̇).
    let inertia = p.wing_inertia;
    let mut wing_spin = 0.0;
    let mut hinge_sum = 0.0;
    for i in 0..ph.pairs {
        wing_spin += inertia * (ws.y + y[WING_RATES + i]);
        hinge_sum += hinge_torques[i];
    }
    let momentum = ph.sub.linear.component_mul(&vs);
    let spin = ph.sub.rotational.component_mul(&ws) + Vector3::new(0.0, wing_spin, 0.0);
    let vs_dot = (fs - ws.cross(&momentum)).component_div(&ph.sub.linear);
    let mut net = ms - ws.cross(&spin) - vs.cross(&momentum);
    net.y -= hinge_sum;
    let ws_dot = net.component_div(&ph.sub.rotational);

    put(&mut dy, FLOAT_POSITION, &(rf * vf));
    quaternion_rate(&mut dy, FLOAT_ATTITUDE, &qf, &wf);
    put(&mut dy, FLOAT_VELOCITY, &vf_dot);
    put(&mut dy, FLOAT_RATE, &wf_dot);
    put(&mut dy, SUB_POSITION, &(rs * vs));
    quaternion_rate(&mut dy, SUB_ATTITUDE, &qs, &ws);
    put(&mut dy, SUB_VELOCITY, &vs_dot);
    put(&mut dy, SUB_RATE, &ws_dot);
    for i in 0..ph.pairs {
        dy[WING_ANGLES + i] = y[WING_RATES + i];
        dy[WING_RATES + i] = hinge_torques[i] / inertia - ws_dot.y;
    }
    dy[THRUST] = (a.thrust_cmd - thrust) / p.thrust_time_constant;
    let disk = (2.0 * rho * p.thrust_disk_area).sqrt();
    dy[THRUSTER_ENERGY] = thrust.abs().powf(1.5) / disk;
    let out = Outputs {
        tension,
        stretch,
        wing_thrust,
    };
    (dy, true, out)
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
