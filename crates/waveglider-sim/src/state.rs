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
    /// hull, wings and stops first, then the propeller, then the rudder. Entry i is called
    /// [`State::ENTRY_NAMES`]`[i]`.
    pub fn to_array(&self) -> [f64; State::LEN] {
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

    /// The state whose [`State::to_array`] is `a` (bit for bit).
    pub fn from_array(a: &[f64; State::LEN]) -> Self {
        State {
            time: a[0],
            position: Vector3::new(a[1], a[2], a[3]),
            attitude: Quaternion::new(a[4], a[5], a[6], a[7]),
            joints: [a[8], a[9]],
            twist: Vector6::new(a[10], a[11], a[12], a[13], a[14], a[15]),
            joint_rates: [a[16], a[17]],
            limits: [a[18], a[19]],
            thrust: a[20],
            propeller_energy: a[21],
            rudder: a[22],
            rudder_energy: a[23],
        }
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

/// Declares the state's quantities once: each field of [`State`] with its key (the name a
/// saved state and an error use) and, for an array, its element indices. Generates
/// [`Keys`], [`State::KEYS`], [`State::QUANTITIES`], [`State::ENTRY_NAMES`] and [`State::LEN`].
macro_rules! quantities {
    ($($field:ident: $key:literal $([$($i:literal)*])?;)*) => {
        /// The key of every quantity of [`State`], by field: the names of a saved state (the
        /// Python package's state dict) and of the state's entries in errors.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub struct Keys {
            $(
                #[doc = concat!("`", $key, "`")]
                pub $field: &'static str,
            )*
        }

        impl State {
            /// Every quantity's key, by field.
            pub const KEYS: Keys = Keys { $($field: $key,)* };

            /// Every quantity's key and how many numbers it holds, in the order of
            /// [`State::to_array`].
            pub const QUANTITIES: &[(&str, usize)] =
                &[$(($key, quantities!(@len $([$($i)*])?)),)*];

            /// The name of every entry of [`State::to_array`]: `key` for a single number,
            /// `key[i]` for an array's element.
            pub const ENTRY_NAMES: &[&str] =
                &quantities!(@names [] $($key $([$($i)*])?;)*);
        }
    };
    (@len) => { 1 };
    (@len [$($i:literal)*]) => { [$($i),*].len() };
    (@names [$($done:expr,)*]) => { [$($done,)*] };
    (@names [$($done:expr,)*] $key:literal; $($rest:tt)*) => {
        quantities!(@names [$($done,)* $key,] $($rest)*)
    };
    (@names [$($done:expr,)*] $key:literal [$($i:literal)*]; $($rest:tt)*) => {
        quantities!(@names [$($done,)* $(concat!($key, "[", $i, "]"),)*] $($rest)*)
    };
}

quantities! {
    time: "time";
    position: "position" [0 1 2];
    attitude: "attitude_wxyz" [0 1 2 3];
    joints: "joints" [0 1];
    twist: "twist" [0 1 2 3 4 5];
    joint_rates: "joint_rates" [0 1];
    limits: "limits" [0 1];
    thrust: "thrust";
    propeller_energy: "propeller_energy";
    rudder: "rudder";
    rudder_energy: "rudder_energy";
}

impl State {
    /// How many numbers the state holds.
    pub const LEN: usize = State::ENTRY_NAMES.len();
}

/// The keys of the [`Command`](crate::sim::Command) saved beside a state: `command_` and the
/// key of the quantity it commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CommandKeys {
    /// `command_limits`: the stop angles commanded.
    pub limits: &'static str,
    /// `command_thrust`: the thrust commanded.
    pub thrust: &'static str,
    /// `command_rudder`: the rudder deflection commanded.
    pub rudder: &'static str,
}

impl CommandKeys {
    /// The command's keys.
    pub const KEYS: CommandKeys = CommandKeys {
        limits: "command_limits",
        thrust: "command_thrust",
        rudder: "command_rudder",
    };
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Config, DEFAULT_DT, SimError, Simulator};

    #[test]
    fn the_quantities_lay_out_the_array() {
        let total: usize = State::QUANTITIES.iter().map(|(_, n)| n).sum();
        assert_eq!(total, State::LEN);
        assert_eq!(State::LEN, 24);
        let mut i = 0;
        for (key, n) in State::QUANTITIES {
            for k in 0..*n {
                let expected = if *n == 1 {
                    key.to_string()
                } else {
                    format!("{key}[{k}]")
                };
                assert_eq!(State::ENTRY_NAMES[i], expected);
                i += 1;
            }
        }
        let k = State::KEYS;
        let by_field = [
            k.time,
            k.position,
            k.attitude,
            k.joints,
            k.twist,
            k.joint_rates,
            k.limits,
            k.thrust,
            k.propeller_energy,
            k.rudder,
            k.rudder_energy,
        ];
        let keys: Vec<_> = State::QUANTITIES.iter().map(|(key, _)| *key).collect();
        assert_eq!(keys, by_field);
    }

    #[test]
    fn from_array_inverts_to_array_bit_for_bit() {
        let a: [f64; State::LEN] = std::array::from_fn(|i| -0.5 + i as f64 * 0.37);
        let mut b = a;
        b[3] = -0.0;
        for a in [a, b] {
            let back = State::from_array(&a).to_array();
            assert_eq!(back.map(f64::to_bits), a.map(f64::to_bits));
        }
    }

    /// The simulator's state check names each entry as the table does.
    #[test]
    fn a_non_finite_entry_is_named_from_the_table() {
        let sim = Simulator::new(Config::default(), DEFAULT_DT).unwrap();
        for (i, name) in State::ENTRY_NAMES.iter().enumerate() {
            let mut a = sim.state().to_array();
            a[i] = f64::NAN;
            match sim.check_state(&State::from_array(&a)) {
                Err(SimError::NotFinite { name: got, .. }) => {
                    assert_eq!(got, format!("state.{name}"))
                }
                other => panic!("entry {i}: {other:?}"),
            }
        }
    }
}
