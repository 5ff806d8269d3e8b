//! The simulator's state: plain data that can be copied, saved and restored bitwise.

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector6};

/// The full state of the vehicle and its actuators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// t, simulation time (s).
    pub time: f64,
    /// η₁, hull position in the inertial NED frame (m).
    pub position: Vector3<f64>,
    /// Hull attitude, body-to-inertial unit quaternion (w, x, y, z).
    pub attitude: Quaternion<f64>,
    /// (q₁, q₂), joint angles (rad).
    pub joints: [f64; 2],
    /// ν = [u v w p q r], body-frame twist (m/s, rad/s).
    pub twist: Vector6<f64>,
    /// (q̇₁, q̇₂), joint rates (rad/s).
    pub joint_rates: [f64; 2],
    /// Current stop angles L₁, L₂ (rad), moving toward their commands at a limited rate.
    pub limits: [f64; 2],
    /// Current propeller thrust (N), lagging its command.
    pub thrust: f64,
    /// Propeller electrical energy used since reset (J).
    pub propeller_energy: f64,
    /// δ, rudder deflection (rad; positive turns to starboard), moving toward its command at
    /// a limited rate. 0 without a rudder.
    pub rudder: f64,
    /// Rudder actuator electrical energy used since reset (J).
    pub rudder_energy: f64,
}

impl State {
    /// At rest at `position` with ZYX `rpy` (rad), joints `joints`, stops at `limit`.
    pub fn at_rest(position: Vector3<f64>, rpy: [f64; 3], joints: [f64; 2], limit: f64) -> Self {
        State {
            time: 0.0,
            position,
            attitude: UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]).into_inner(),
            joints,
            twist: Vector6::zeros(),
            joint_rates: [0.0; 2],
            limits: [limit; 2],
            thrust: 0.0,
            propeller_energy: 0.0,
            rudder: 0.0,
            rudder_energy: 0.0,
        }
    }

    /// The attitude as a unit quaternion (normalised).
    pub fn unit_attitude(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_quaternion(self.attitude)
    }

    /// (roll φ, pitch θ, yaw ψ), ZYX convention (rad).
    pub fn rpy(&self) -> [f64; 3] {
        let (r, p, y) = self.unit_attitude().euler_angles();
        [r, p, y]
    }

    /// Hull velocity in the inertial frame, η̇₁ = R v (m/s).
    pub fn inertial_velocity(&self) -> Vector3<f64> {
        self.unit_attitude() * Vector3::new(self.twist[0], self.twist[1], self.twist[2])
    }

    /// Every number of the state, in a fixed order (for finiteness checks and hashing): the
    /// hull, wings and stops first, then the propeller, then the rudder.
    pub fn to_array(&self) -> [f64; 24] {
        let q = &self.attitude;
        let t = &self.twist;
        [
            self.time,
            self.position.x,
            self.position.y,
            self.position.z,
            q.w,
            q.i,
            q.j,
            q.k,
            self.joints[0],
            self.joints[1],
            t[0],
            t[1],
            t[2],
            t[3],
            t[4],
            t[5],
            self.joint_rates[0],
            self.joint_rates[1],
            self.limits[0],
            self.limits[1],
            self.thrust,
            self.propeller_energy,
            self.rudder,
            self.rudder_energy,
        ]
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

/// The physical envelope: bounds no glider state reaches in the validated seas (the vehicle
/// moves at well under 1 m/s, wave orbital speeds are at most A ω = 4 m/s, the wings swing at a
/// few rad/s, and a configuration whose thrust or stops could take it beyond them is refused). A step whose result leaves it, like a step that turns non-finite, is refused:
/// the simulator keeps the last state inside it and reports divergence. One owner for these
/// numbers: the observation bounds and the Python package read them from here.
pub mod envelope {
    /// Largest hull speed (m/s), |(u, v, w)|.
    pub const MAX_SPEED_M_S: f64 = 10.0;
    /// Largest hull angular rate (rad/s), |(p, q, r)|.
    pub const MAX_BODY_RATE_RAD_S: f64 = 20.0;
    /// Largest joint rate (rad/s), |q̇ᵢ| (a light wing slammed onto its stop by a strong flow
    /// reaches about a hundred).
    pub const MAX_JOINT_RATE_RAD_S: f64 = 500.0;
    /// Largest joint angle (rad), |qᵢ| (a wing folded onto the hull is at π/2).
    pub const MAX_JOINT_ANGLE_RAD: f64 = std::f64::consts::PI;
    /// Largest hull depth or height about the mean surface (m), |z|.
    pub const MAX_DEPTH_M: f64 = 2000.0;
    /// Quaternion norm tolerance accepted from a caller's state (–).
    pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

    /// Every bound, by name (for documentation and the Python package).
    pub const BOUNDS: [(&str, f64); 5] = [
        ("max_speed_m_s", MAX_SPEED_M_S),
        ("max_body_rate_rad_s", MAX_BODY_RATE_RAD_S),
        ("max_joint_rate_rad_s", MAX_JOINT_RATE_RAD_S),
        ("max_joint_angle_rad", MAX_JOINT_ANGLE_RAD),
        ("max_depth_m", MAX_DEPTH_M),
    ];
}

impl State {
    /// The first envelope bound this state breaks, as (quantity, value, bound), or None when
    /// it is inside the envelope (a non-finite entry breaks a bound too: NaN compares false).
    /// Comparisons only, on squared norms: cheap enough to run after every physics step.
    #[inline]
    pub fn envelope_violation(&self) -> Option<(&'static str, f64, f64)> {
        use envelope::*;
        let t = &self.twist;
        let speed2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
        let rate2 = t[3] * t[3] + t[4] * t[4] + t[5] * t[5];
        let within = |v: f64, bound: f64| v <= bound; // false for NaN
        if !within(speed2, MAX_SPEED_M_S * MAX_SPEED_M_S) {
            return Some(("hull speed (m/s)", speed2.sqrt(), MAX_SPEED_M_S));
        }
        if !within(rate2, MAX_BODY_RATE_RAD_S * MAX_BODY_RATE_RAD_S) {
            return Some((
                "hull angular rate (rad/s)",
                rate2.sqrt(),
                MAX_BODY_RATE_RAD_S,
            ));
        }
        for (name, v) in [
            ("joint rate q̇₁ (rad/s)", self.joint_rates[0]),
            ("joint rate q̇₂ (rad/s)", self.joint_rates[1]),
        ] {
            if !within(v.abs(), MAX_JOINT_RATE_RAD_S) {
                return Some((name, v, MAX_JOINT_RATE_RAD_S));
            }
        }
        for (name, v) in [
            ("joint angle q₁ (rad)", self.joints[0]),
            ("joint angle q₂ (rad)", self.joints[1]),
        ] {
            if !within(v.abs(), MAX_JOINT_ANGLE_RAD) {
                return Some((name, v, MAX_JOINT_ANGLE_RAD));
            }
        }
        if !within(self.position.z.abs(), MAX_DEPTH_M) {
            return Some(("depth z (m)", self.position.z, MAX_DEPTH_M));
        }
        None
    }

    /// True when inside the [`envelope`] and finite.
    #[inline]
    pub fn is_physical(&self) -> bool {
        self.is_finite() && self.envelope_violation().is_none()
    }
}
