//! The sea: one [`Sea`] that everything samples — the surface height and the water's velocity
//! at a point and time — and nothing else restates a wave parameter.
//!
//! - [`regular`]: the paper's Airy wave (bitwise as it always was when it travels toward +x);
//! - [`spectrum`]: irregular, optionally directional seas (JONSWAP, Pierson–Moskowitz) as sums
//!   of linear components;
//! - [`current`]: a uniform, steady current added to every water velocity.
//!
//! Conventions (NED, z down, SI): the height h is the surface's z, so a crest is negative;
//! the velocity is inertial and includes the current. Below the mean level the orbital
//! velocity of a component decays as e^{−k z}; above it (z < 0, inside a crest) the
//! attenuation is clamped at its z = 0 value (the paper's choice, kept; Wheeler stretching is
//! the option `sea.stretching = "wheeler"`, sampled by [`flow`], which also gives the water's
//! acceleration). Replacing a sea ([`Sea::set`]) allocates nothing once the component count
//! is not larger than before.

pub mod current;
pub mod flow;
pub mod incremental;
pub mod lanes;
mod phasor;
pub mod regular;
pub mod spectrum;

use nalgebra::{Matrix3, Vector3};

use crate::error::ConfigError;
use crate::hull::{self, Hydrostatics};
use crate::params::{CurrentParams, SeaKind, SeaParams};
use crate::simd::{F64x4, Lane, Lane4, Pack, exp_neg, if_else, sin_cos_lanes};
use crate::trig::{BRANCHLESS_LIMIT, sin_cos};
pub use current::Current;
pub use flow::{Flow, FlowSample, LocalFlow};
use incremental::{LaneCells, TrackerCells};
pub use incremental::{Probe, Tracker};
pub use lanes::LaneTable;
use lanes::SpectralPack;
use num_traits::Zero;
pub use regular::{Wave, WaveSample};
pub use spectrum::Components;

/// A sea: waves (regular or spectral) and a current, built from their parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Sea {
    params: SeaParams,
    regular: Wave,
    /// (sin, cos) of the mean direction, and whether it is exactly +x (the paper's path).
    direction: (f64, f64),
    along_x: bool,
    components: Components,
    current: Current,
    current_params: CurrentParams,
}

impl Sea {
    /// The sea described by `sea` and `current` (validated).
    pub fn new(sea: &SeaParams, current: &CurrentParams) -> Result<Self, ConfigError> {
        let mut out = Sea {
            params: *sea,
            regular: Wave::CALM,
            direction: (0.0, 1.0),
            along_x: true,
            components: Components::default(),
            current: Current::NONE,
            current_params: *current,
        };
        out.set(sea, current)?;
        Ok(out)
    }

    /// Replaces the sea in place (validated first; on error nothing changes). Allocates
    /// nothing when the new sea has no more components than any sea this one held.
    pub fn set(&mut self, sea: &SeaParams, current: &CurrentParams) -> Result<(), ConfigError> {
        sea.validate()?;
        current.validate()?;
        self.params = *sea;
        self.regular = Wave::new(sea);
        self.along_x = sea.direction_deg == 0.0;
        self.direction = sea.direction_deg.to_radians().sin_cos();
        self.current = Current::new(current);
        self.current_params = *current;
        if sea.kind.is_spectral() {
            spectrum::synthesize(sea, &mut self.components);
        } else {
            self.components.clear();
        }
        Ok(())
    }

    /// The waves' parameters.
    pub fn params(&self) -> &SeaParams {
        &self.params
    }

    /// The current's parameters.
    pub fn current_params(&self) -> &CurrentParams {
        &self.current_params
    }

    /// The current.
    pub fn current(&self) -> &Current {
        &self.current
    }

    /// Which kind of sea.
    pub fn kind(&self) -> SeaKind {
        self.params.kind
    }

    /// The regular wave, for a regular sea.
    pub fn regular(&self) -> Option<&Wave> {
        (self.params.kind == SeaKind::Regular).then_some(&self.regular)
    }

    /// The components of a spectral sea (empty for a regular one).
    pub fn components(&self) -> &Components {
        &self.components
    }

    /// The surface height h at (x, y) and time t (m, NED: negative above the mean level).
    #[inline]
    pub fn height(&self, x: f64, y: f64, t: f64) -> f64 {
        if self.params.kind.is_spectral() {
            return self.spectral(&Vector3::new(x, y, 0.0), t, false).height;
        }
        if self.along_x {
            self.regular.height(x, t)
        } else {
            let (s, c) = self.direction;
            self.regular.height(x * c + y * s, t)
        }
    }

    /// The surface height above `p` and the water's velocity at `p` (inertial, current
    /// included) at time t.
    #[inline]
    pub fn sample(&self, p: &Vector3<f64>, t: f64) -> WaveSample {
        let out = if self.params.kind.is_spectral() {
            self.spectral(p, t, true)
        } else {
            regular_sample(&self.regular, self.direction, self.along_x, p, t)
        };
        with_current(out, &self.current.velocity, self.current.is_flowing())
    }

    /// The sum over the components: one sin/cos pair and (when `velocity`) one exp each,
    /// four components at a time in lanes, with four partial sums added in a fixed order
    /// at the end. Phases beyond the branch-free reduction's range (hours of simulated time,
    /// kilometres from the origin) take the exact sin/cos lane by lane, with the same bits
    /// wherever both are valid.
    #[inline]
    fn spectral(&self, p: &Vector3<f64>, t: f64, velocity: bool) -> WaveSample {
        let c = &self.components;
        let bound = c.max_wavenumber * (p.x.abs() + p.y.abs())
            + c.max_frequency * t.abs()
            + 2.0 * std::f64::consts::PI;
        spectral_sum(c, p, t, velocity, bound >= BRANCHLESS_LIMIT)
    }
}

/// Σ over the packs of components at `p` and `t`, four components at a time in the lane
/// type ([`F64x4`]); `exact` takes each lane's sin/cos from the scalar [`sin_cos`] (valid for
/// any phase) instead of the branch-free [`sin_cos_lanes`].
#[inline(always)]
fn spectral_sum(
    c: &Components,
    p: &Vector3<f64>,
    t: f64,
    velocity: bool,
    exact: bool,
) -> WaveSample {
    let (x, y, time) = (F64x4::splat(p.x), F64x4::splat(p.y), F64x4::splat(t));
    let depth = F64x4::splat(p.z.max(0.0));
    let zero = F64x4::zero();
    let (mut elevation, mut vx, mut vy, mut vz) = (zero, zero, zero, zero);
    for pack in &c.packs {
        let theta =
            F64x4(pack.kx) * x + F64x4(pack.ky) * y - F64x4(pack.omega) * time + F64x4(pack.phase);
        let (s, cs) = if exact {
            F64x4::from_lane_pairs(|l| sin_cos(theta.0[l]))
        } else {
            sin_cos_lanes(theta)
        };
        elevation += F64x4(pack.amplitude) * cs;
        if velocity {
            let orbital = F64x4(pack.speed) * exp_neg(-F64x4(pack.k) * depth);
            let horizontal = orbital * cs;
            vx += horizontal * F64x4(pack.cos_dir);
            vy += horizontal * F64x4(pack.sin_dir);
            vz -= orbital * s;
        }
    }
    let sum = |v: F64x4| (v.0[0] + v.0[1]) + (v.0[2] + v.0[3]);
    WaveSample {
        height: -sum(elevation),
        velocity: Vector3::new(sum(vx), sum(vy), sum(vz)),
    }
}

/// A regular wave along its direction: the paper's path when it travels toward +x, else the
/// same wave at the point's distance along the direction, its horizontal velocity turned.
#[inline(always)]
fn regular_sample<T: Lane>(
    wave: &Wave<T>,
    direction: (T, T),
    along_x: T::Mask,
    p: &Vector3<T>,
    t: T,
) -> WaveSample<T> {
    if_else(
        along_x,
        #[inline(always)]
        || wave.sample(p, t),
        #[inline(always)]
        || {
            let (s, c) = direction;
            let along = Vector3::new(p.x * c + p.y * s, T::zero(), p.z);
            let mut w = wave.sample(&along, t);
            let u = w.velocity.x;
            w.velocity.x = u * c;
            w.velocity.y = u * s;
            w
        },
    )
}

/// The current added to a sample's velocity where it flows (still water adds nothing, bit
/// for bit).
#[inline(always)]
fn with_current<T: Lane>(
    out: WaveSample<T>,
    current: &Vector3<T>,
    flowing: T::Mask,
) -> WaveSample<T> {
    if_else(
        flowing,
        #[inline(always)]
        || WaveSample {
            height: out.height,
            velocity: out.velocity + current,
        },
        #[inline(always)]
        || out,
    )
}

/// What the loads read of the water, for one env ([`Sea`]) or a pack of envs ([`SeaPack`]).
pub trait Water<T: Lane>: Flow<T> {
    /// [`Sea::sample`].
    fn sample(&self, p: &Vector3<T>, t: T) -> WaveSample<T>;
    /// The sample at the vehicle's `probe`: [`Water::sample`] unless the sea is summed
    /// incrementally ([`incremental`]), where each probe advances its own phasors.
    #[inline(always)]
    fn sample_at(&self, probe: Probe, p: &Vector3<T>, t: T) -> WaveSample<T> {
        let _ = probe;
        self.sample(p, t)
    }
    /// The strip model's hydrostatics ([`hull::ellipsoid_strips`]).
    fn strip_hydrostatics(
        &self,
        semi_axes: &Vector3<T>,
        rotation: &Matrix3<T>,
        position: &Vector3<T>,
        time: T,
        slices: usize,
    ) -> Hydrostatics<T>;
    /// The current's velocity (inertial).
    fn current_velocity(&self) -> Vector3<T>;
    /// Where the current flows.
    fn current_flowing(&self) -> T::Mask;
    /// The water near `p` ([`Sea::local_flow`]).
    fn local_flow(&self, p: &Vector3<T>, t: T) -> LocalFlow<T>;
}

impl Water<f64> for Sea {
    #[inline(always)]
    fn sample(&self, p: &Vector3<f64>, t: f64) -> WaveSample {
        Sea::sample(self, p, t)
    }
    #[inline]
    fn strip_hydrostatics(
        &self,
        semi_axes: &Vector3<f64>,
        rotation: &Matrix3<f64>,
        position: &Vector3<f64>,
        time: f64,
        slices: usize,
    ) -> Hydrostatics {
        hull::ellipsoid_strips(
            semi_axes,
            rotation,
            position,
            |x, y| self.height(x, y, time),
            slices,
        )
    }
    #[inline(always)]
    fn current_velocity(&self) -> Vector3<f64> {
        self.current.velocity
    }
    #[inline(always)]
    fn current_flowing(&self) -> bool {
        self.current.is_flowing()
    }
    #[inline]
    fn local_flow(&self, p: &Vector3<f64>, t: f64) -> LocalFlow {
        Sea::local_flow(self, p, t)
    }
}

/// One env's sea with its incremental tracker: [`Water::sample_at`] advances the probe's
/// phasors ([`incremental`]); everything else is the sea's.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tracked<'a> {
    pub(crate) sea: &'a Sea,
    pub(crate) cells: TrackerCells<'a>,
}

impl Flow<f64> for Tracked<'_> {
    #[inline(always)]
    fn sample_flow(&self, p: &Vector3<f64>, t: f64) -> FlowSample {
        self.sea.sample_flow(p, t)
    }
    #[inline(always)]
    fn stretched(&self) -> bool {
        self.sea.stretched()
    }
}

impl Water<f64> for Tracked<'_> {
    #[inline(always)]
    fn sample(&self, p: &Vector3<f64>, t: f64) -> WaveSample {
        self.sea.sample(p, t)
    }
    #[inline(always)]
    fn sample_at(&self, probe: Probe, p: &Vector3<f64>, t: f64) -> WaveSample {
        let out = self.cells.sample(self.sea, probe, p, t);
        with_current(
            out,
            &self.sea.current.velocity,
            self.sea.current.is_flowing(),
        )
    }
    #[inline]
    fn strip_hydrostatics(
        &self,
        semi_axes: &Vector3<f64>,
        rotation: &Matrix3<f64>,
        position: &Vector3<f64>,
        time: f64,
        slices: usize,
    ) -> Hydrostatics {
        self.sea
            .strip_hydrostatics(semi_axes, rotation, position, time, slices)
    }
    #[inline(always)]
    fn current_velocity(&self) -> Vector3<f64> {
        self.sea.current.velocity
    }
    #[inline(always)]
    fn current_flowing(&self) -> bool {
        self.sea.current.is_flowing()
    }
    #[inline]
    fn local_flow(&self, p: &Vector3<f64>, t: f64) -> LocalFlow {
        self.sea.local_flow(p, t)
    }
}

/// Each lane's regular wave, direction (sin, cos) and whether it travels along +x.
type RegularPack<L> = (Wave<L>, (L, L), <L as Lane>::Mask);

/// The seas of a pack of envs, sampled in lanes: regular seas each with its own wave,
/// direction and current; spectral seas by the lane sum over their interleaved components
/// ([`lanes`]), lane l summing env l's components; a pack mixing both takes each lane's
/// from its own kind by a select. Bitwise each lane's [`Sea::sample`].
#[derive(Debug, Clone, Copy)]
pub struct SeaPack<'a, L: Lane4> {
    seas: [&'a Sea; 4],
    regular: Option<RegularPack<L>>,
    spectral: Option<SpectralPack<'a, L>>,
    tracking: Option<LaneCells<'a, L>>,
    current: Vector3<L>,
    flowing: L::Mask,
}

impl<'a, L: Lane4> SeaPack<'a, L> {
    /// The pack of `seas` (lane l: `seas[l]`, its incremental tracker `trackers[l]`), their
    /// spectral components and trackers interleaved into `table` (which keeps its memory from
    /// call to call; [`LaneTable::scatter`] writes the trackers back).
    pub fn new(seas: [&'a Sea; 4], trackers: [&Tracker; 4], table: &'a mut LaneTable) -> Self {
        let regular = seas.iter().any(|s| !s.params.kind.is_spectral()).then(|| {
            (
                Wave::pack(seas.map(|s| &s.regular)),
                (
                    f64::pack(seas.map(|s| &s.direction.0)),
                    f64::pack(seas.map(|s| &s.direction.1)),
                ),
                L::mask_from_array(seas.map(|s| s.along_x)),
            )
        });
        let (spectral, tracking) = table.fill(seas, trackers);
        SeaPack {
            seas,
            regular,
            spectral,
            tracking,
            current: Pack::pack(seas.map(|s| &s.current.velocity)),
            flowing: L::mask_from_array(seas.map(|s| s.current.is_flowing())),
        }
    }
}

/// The vectors `f` reads of four lanes' samples `w`, packed (lane l from `w[l]`).
#[inline(always)]
fn packed3<L: Lane4, S>(w: &[S; 4], f: impl Fn(&S) -> Vector3<f64>) -> Vector3<L> {
    let v = w.each_ref().map(f);
    Vector3::new(
        L::from_array(v.map(|u| u.x)),
        L::from_array(v.map(|u| u.y)),
        L::from_array(v.map(|u| u.z)),
    )
}

/// Lane `l` of a packed vector.
#[inline(always)]
fn lane3<L: Lane4>(v: &Vector3<L>, l: usize) -> Vector3<f64> {
    Vector3::new(v.x.to_array()[l], v.y.to_array()[l], v.z.to_array()[l])
}

impl<L: Lane4> Water<L> for SeaPack<'_, L> {
    #[inline(always)]
    fn sample(&self, p: &Vector3<L>, t: L) -> WaveSample<L> {
        let out = match (&self.regular, &self.spectral) {
            (Some((wave, direction, along_x)), None) => {
                regular_sample(wave, *direction, *along_x, p, t)
            }
            (None, Some(spectral)) => lanes::spectral_lanes(spectral, p, t),
            (Some((wave, direction, along_x)), Some(spectral)) => if_else(
                spectral.mask,
                #[inline(always)]
                || lanes::spectral_lanes(spectral, p, t),
                #[inline(always)]
                || regular_sample(wave, *direction, *along_x, p, t),
            ),
            (None, None) => unreachable!("every sea is regular or spectral"),
        };
        with_current(out, &self.current, self.flowing)
    }
    #[inline(always)]
    fn sample_at(&self, probe: Probe, p: &Vector3<L>, t: L) -> WaveSample<L> {
        let (Some(spectral), Some(cells)) = (&self.spectral, &self.tracking) else {
            return self.sample(p, t);
        };
        let out = match &self.regular {
            None => lanes::incremental_lanes(spectral, cells, probe, p, t),
            Some((wave, direction, along_x)) => if_else(
                spectral.mask,
                #[inline(always)]
                || lanes::incremental_lanes(spectral, cells, probe, p, t),
                #[inline(always)]
                || regular_sample(wave, *direction, *along_x, p, t),
            ),
        };
        with_current(out, &self.current, self.flowing)
    }
    fn strip_hydrostatics(
        &self,
        semi_axes: &Vector3<L>,
        rotation: &Matrix3<L>,
        position: &Vector3<L>,
        time: L,
        slices: usize,
    ) -> Hydrostatics<L> {
        let time = time.to_array();
        let h: [Hydrostatics; 4] = std::array::from_fn(|l| {
            hull::ellipsoid_strips(
                &lane3(semi_axes, l),
                &crate::simd::lane_of(rotation, l),
                &lane3(position, l),
                |x, y| self.seas[l].height(x, y, time[l]),
                slices,
            )
        });
        Hydrostatics {
            volume: L::from_array(h.map(|x| x.volume)),
            centroid: Pack::pack(h.each_ref().map(|x| &x.centroid)),
        }
    }
    #[inline(always)]
    fn current_velocity(&self) -> Vector3<L> {
        self.current
    }
    #[inline(always)]
    fn current_flowing(&self) -> L::Mask {
        self.flowing
    }
    /// Lane by lane (no vehicle on the lane kernel reads it yet).
    fn local_flow(&self, p: &Vector3<L>, t: L) -> LocalFlow<L> {
        let t = t.to_array();
        let w: [LocalFlow; 4] =
            std::array::from_fn(|l| self.seas[l].local_flow(&lane3(p, l), t[l]));
        LocalFlow {
            flow: FlowSample {
                height: L::from_array(w.map(|s| s.flow.height)),
                velocity: packed3(&w, |s| s.flow.velocity),
                acceleration: packed3(&w, |s| s.flow.acceleration),
            },
            slope: [0, 1].map(|i| L::from_array(w.map(|s| s.slope[i]))),
            curvature: [0, 1, 2].map(|i| L::from_array(w.map(|s| s.curvature[i]))),
            rate: L::from_array(w.map(|s| s.rate)),
            rate2: L::from_array(w.map(|s| s.rate2)),
            slope_rate: [0, 1].map(|i| L::from_array(w.map(|s| s.slope_rate[i]))),
            jerk: packed3(&w, |s| s.jerk),
            gradient: Matrix3::from_fn(|i, j| L::from_array(w.map(|s| s.gradient[(i, j)]))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{Config, Spreading};

    fn spectral(spreading: Spreading) -> Sea {
        let mut sea = Config::calibrated().sea;
        sea.kind = SeaKind::Jonswap;
        sea.spreading_s = spreading;
        sea.direction_deg = 30.0;
        Sea::new(&sea, &CurrentParams::NONE).unwrap()
    }

    #[test]
    fn regular_along_x_is_the_papers_wave_bit_for_bit() {
        let config = Config::calibrated();
        let sea = Sea::new(&config.sea, &config.current).unwrap();
        let wave = Wave::new(&config.sea);
        for (x, z, t) in [(0.3, 0.1, 0.7), (-4.0, 0.4, 12.5), (10.0, -0.1, 3.0)] {
            let p = Vector3::new(x, 1.7, z);
            let (a, b) = (sea.sample(&p, t), wave.sample(&p, t));
            assert_eq!(a.height.to_bits(), b.height.to_bits());
            for i in 0..3 {
                assert_eq!(a.velocity[i].to_bits(), b.velocity[i].to_bits());
            }
            assert_eq!(sea.height(x, 1.7, t).to_bits(), wave.height(x, t).to_bits());
        }
    }

    #[test]
    fn a_turned_regular_wave_is_the_same_wave_along_its_direction() {
        let mut params = Config::calibrated().sea;
        params.direction_deg = 90.0;
        let turned = Sea::new(&params, &CurrentParams::NONE).unwrap();
        let wave = Wave::new(&params);
        let (along, t) = (2.3, 1.1);
        let a = turned.sample(&Vector3::new(0.0, along, 0.2), t);
        let b = wave.sample(&Vector3::new(along, 0.0, 0.2), t);
        assert!((a.height - b.height).abs() < 1e-15);
        assert!(a.velocity.x.abs() < 1e-15 && (a.velocity.y - b.velocity.x).abs() < 1e-15);
        assert_eq!(a.velocity.z, b.velocity.z);
    }

    #[test]
    fn height_and_sample_agree_and_velocity_is_the_surface_rate() {
        for spreading in [
            Spreading::Named(crate::params::SpreadingRule::None),
            Spreading::CosTwoS(2.0),
        ] {
            let sea = spectral(spreading);
            let (x, y, t, eps) = (1.3, -0.4, 7.7, 1e-6);
            let p = Vector3::new(x, y, 0.0);
            assert_eq!(sea.height(x, y, t), sea.sample(&p, t).height);
            // Linear kinematic surface condition at z = 0: ∂h/∂t = w.
            let dh = (sea.height(x, y, t + eps) - sea.height(x, y, t - eps)) / (2.0 * eps);
            assert!((dh - sea.sample(&p, t).velocity.z).abs() < 1e-7);
        }
    }

    #[test]
    fn the_velocity_field_is_divergence_free_and_irrotational_below_the_surface() {
        let sea = spectral(Spreading::CosTwoS(3.0));
        let h = 1e-4;
        let v = |x: f64, y: f64, z: f64| sea.sample(&Vector3::new(x, y, z), 4.2).velocity;
        for (x, y, z) in [(0.0, 0.0, 0.3), (2.5, -1.0, 0.8), (-7.0, 3.0, 1.5)] {
            let d = |i: usize, f: &dyn Fn(f64) -> Vector3<f64>| (f(h)[i] - f(-h)[i]) / (2.0 * h);
            let dx = |s: f64| v(x + s, y, z);
            let dy = |s: f64| v(x, y + s, z);
            let dz = |s: f64| v(x, y, z + s);
            let scale = v(x, y, z).norm().max(1e-3) * 3.0;
            let divergence = d(0, &dx) + d(1, &dy) + d(2, &dz);
            let curl = Vector3::new(
                d(2, &dy) - d(1, &dz),
                d(0, &dz) - d(2, &dx),
                d(1, &dx) - d(0, &dy),
            );
            assert!(divergence.abs() < 1e-6 * scale, "div {divergence}");
            assert!(curl.norm() < 1e-6 * scale, "curl {curl}");
        }
    }

    #[test]
    fn the_current_adds_to_every_velocity() {
        let config = Config::calibrated();
        let still = Sea::new(&config.sea, &CurrentParams::NONE).unwrap();
        let current = CurrentParams {
            speed_m_s: 0.5,
            direction_deg: 90.0,
        };
        let flowing = Sea::new(&config.sea, &current).unwrap();
        let p = Vector3::new(0.4, 0.0, 0.3);
        let dv = flowing.sample(&p, 1.0).velocity - still.sample(&p, 1.0).velocity;
        assert!((dv - Vector3::new(0.0, 0.5, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn far_from_the_origin_and_late_the_exact_path_agrees_with_the_fast_one() {
        let sea = spectral(Spreading::CosTwoS(2.0));
        let c = sea.components();
        // Just inside the fast path's range, and its exact twin.
        let t = (BRANCHLESS_LIMIT - 10.0) / c.max_frequency;
        let p = Vector3::new(3.0, 1.0, 0.4);
        let fast = spectral_sum(c, &p, t, true, false);
        let exact = spectral_sum(c, &p, t, true, true);
        assert_eq!(fast, exact);
        assert_eq!(sea.sample(&p, t), exact);
        // Beyond it the exact path is taken and stays bounded by the amplitudes.
        let late = sea.sample(&p, 10.0 * t);
        let bound: f64 = c.amplitude.iter().sum();
        assert!(late.height.abs() <= bound && late.velocity.norm() <= 10.0 * bound);
    }

    #[test]
    fn replacing_a_sea_keeps_its_memory_and_a_bad_sea_changes_nothing() {
        let mut params = Config::calibrated().sea;
        params.kind = SeaKind::PiersonMoskowitz;
        let mut sea = Sea::new(&params, &CurrentParams::NONE).unwrap();
        let before = sea.clone();
        let mut bad = params;
        bad.peak_period_s = f64::NAN;
        assert!(sea.set(&bad, &CurrentParams::NONE).is_err());
        assert_eq!(sea, before);
        params.seed = 5;
        let ptr = sea.components().frequency.as_ptr();
        sea.set(&params, &CurrentParams::NONE).unwrap();
        assert_eq!(ptr, sea.components().frequency.as_ptr());
        assert_ne!(sea, before);
    }
}
