//! The regular (Airy) wave of the paper's §II-C, travelling toward +x.
//!
//! Surface (eq. 3, NED, z down): h(x, t) = −A cos(k x − ω_w t + φ₀).
//! Particle velocity (eq. 5): ν_c = A ω_w e^{−k z} [cos θ, 0, −sin θ]ᵀ with θ = k x − ω_w t + φ₀.
//! Above the mean level (z < 0) the exponent is clamped at z = 0 (the paper is silent there;
//! Wheeler stretching, which maps the instantaneous surface to z = 0, is the alternative).
//! Cost: one sin/cos pair and one exp per evaluation. [`super::Sea`] turns it toward another
//! direction and adds the current.

use nalgebra::Vector3;

use crate::params::SeaParams;
use crate::simd::{Lane, Select, pack_fields};

/// A regular wave travelling toward +x (for k > 0), with its derived wavenumber.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wave<T: Lane = f64> {
    /// A, amplitude (m).
    pub amplitude: T,
    /// ω_w, angular frequency (rad/s).
    pub frequency: T,
    /// k, wavenumber (rad/m).
    pub wavenumber: T,
    /// φ₀, phase at x = 0, t = 0 (rad).
    pub phase: T,
}

pack_fields!(Wave {
    amplitude,
    frequency,
    wavenumber,
    phase
});

/// The wave's state at one point and time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveSample<T: Lane = f64> {
    /// Surface height h (m, NED: negative is a crest above the mean level).
    pub height: T,
    /// Water particle velocity at the point, inertial frame (m/s).
    pub velocity: Vector3<T>,
}

impl<T: Lane> Select<T> for WaveSample<T> {
    #[inline(always)]
    fn select(m: T::Mask, a: Self, b: Self) -> Self {
        WaveSample {
            height: T::select(m, a.height, b.height),
            velocity: Select::select(m, a.velocity, b.velocity),
        }
    }
}

impl<T: Lane> Wave<T> {
    /// The phase θ = k x − ω_w t + φ₀ (rad).
    #[inline(always)]
    pub fn phase_at(&self, x: T, t: T) -> T {
        self.wavenumber * x - self.frequency * t + self.phase
    }

    /// Height above the point's x and the water velocity at the point `p` (inertial, NED).
    #[inline(always)]
    pub fn sample(&self, p: &Vector3<T>, t: T) -> WaveSample<T> {
        let (s, c) = self.phase_at(p.x, t).sin_cos();
        let decay = (-self.wavenumber * p.z.max(T::zero())).exp();
        let speed = self.amplitude * self.frequency * decay;
        WaveSample {
            height: -self.amplitude * c,
            velocity: Vector3::new(speed * c, T::zero(), -speed * s),
        }
    }
}

impl Wave {
    /// The wave described by `sea`; k from dispersion (k = ω²/g) or as given.
    pub fn new(sea: &SeaParams) -> Self {
        Wave {
            amplitude: sea.amplitude_m,
            frequency: sea.frequency_rad_s,
            wavenumber: sea.wavenumber(),
            phase: sea.phase_rad,
        }
    }

    /// Calm water.
    pub const CALM: Wave = Wave {
        amplitude: 0.0,
        frequency: 0.0,
        wavenumber: 0.0,
        phase: 0.0,
    };

    /// Surface height h(x, t) (m, NED).
    #[inline(always)]
    pub fn height(&self, x: f64, t: f64) -> f64 {
        -self.amplitude * self.phase_at(x, t).cos()
    }

    /// Wavelength λ = 2π/k (m); infinite for k = 0.
    pub fn wavelength(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.wavenumber
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Config, Wavenumber, WavenumberRule};

    #[test]
    fn dispersion_gives_deep_water_wavenumber() {
        let mut sea = Config::calibrated().sea;
        sea.wavenumber_rad_m = Wavenumber::Rule(WavenumberRule::Dispersion);
        let w = Wave::new(&sea);
        assert!((w.wavenumber - 2.5 * 2.5 / 9.81).abs() < 1e-12);
    }

    #[test]
    fn velocity_is_the_time_derivative_of_the_surface_at_the_surface() {
        // Linear kinematic surface condition: ∂h/∂t = vertical particle velocity at z = 0.
        let w = Wave::new(&Config::calibrated().sea);
        let (x, t, eps) = (1.3, 0.7, 1e-6);
        let dh = (w.height(x, t + eps) - w.height(x, t - eps)) / (2.0 * eps);
        let v = w.sample(&Vector3::new(x, 0.0, 0.0), t).velocity;
        assert!((dh - v.z).abs() < 1e-8, "{dh} vs {}", v.z);
    }

    #[test]
    fn velocity_decays_with_depth_and_is_clamped_above_the_mean_level() {
        let w = Wave::new(&Config::calibrated().sea);
        let at = |z| w.sample(&Vector3::new(0.0, 0.0, z), 0.0).velocity.norm();
        assert!((at(1.0) / at(0.0) - (-0.6f64).exp()).abs() < 1e-12);
        assert_eq!(at(-0.2), at(0.0));
    }
}
