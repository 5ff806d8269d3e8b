//! A uniform, steady current: the water's velocity everywhere is the sum of the waves' orbital
//! velocity and this one vector (horizontal, inertial NED).
//!
//! Its place in the dynamics (docs/model.md §2): every relative velocity sees it (hull damping
//! and added-mass Coriolis use ν_r = ν − ν_c, the foils and the propeller the relative inflow),
//! and because the hull's added mass reacts to the acceleration *relative to the water*,
//! M_A ν̇_r = M_A (ν̇ − ν̇_c), the loads carry M_A ν̇_c with ν̇_c = −ω × ν_c, the rate at which a
//! constant inertial current turns in the rotating body frame. With it the motion relative to
//! the water is exactly the still-water motion (Galilean invariance, tested).

use nalgebra::Vector3;

use crate::params::CurrentParams;

/// A uniform current.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Current {
    /// The water's velocity (m/s, inertial NED, horizontal).
    pub velocity: Vector3<f64>,
}

impl Current {
    /// Still water.
    pub const NONE: Current = Current {
        velocity: Vector3::new(0.0, 0.0, 0.0),
    };

    /// The current described by `params`.
    pub fn new(params: &CurrentParams) -> Self {
        if params.speed_m_s == 0.0 {
            return Current::NONE;
        }
        let (s, c) = params.direction_deg.to_radians().sin_cos();
        Current {
            velocity: Vector3::new(params.speed_m_s * c, params.speed_m_s * s, 0.0),
        }
    }

    /// True when the water moves (the still-water path adds nothing, bit for bit).
    #[inline]
    pub fn is_flowing(&self) -> bool {
        self.velocity != Vector3::zeros()
    }
}
