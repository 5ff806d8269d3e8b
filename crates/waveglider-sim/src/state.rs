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
