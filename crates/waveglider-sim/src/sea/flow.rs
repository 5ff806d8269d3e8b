//! The water's acceleration and Wheeler stretching: a second way to sample the sea, taken only
//! when an option needs it (the hull's Froude–Krylov force, the wings' added mass, or
//! `sea.stretching = "wheeler"`). The ordinary [`Water::sample`] path is untouched.
//!
//! Linear theory, deep water. For a component of amplitude a, frequency ω, wavenumber k and
//! direction β at phase θ = k (x cos β + y sin β) − ω t + φ, with D the depth attenuation:
//! - velocity u = a ω D [cos θ cos β, cos θ sin β, −sin θ];
//! - local acceleration ∂u/∂t = a ω² D [sin θ cos β, sin θ sin β, cos θ] (the convective
//!   part u·∇u is second order in the amplitude and left out).
//!
//! D = e^{−k max(z, 0)} with `"clamp"` (bit for bit the ordinary path's velocity), or
//! e^{−k max(z − h, 0)} with `"wheeler"`, h the total surface height above the point (Wheeler
//! 1970, deep water: the instantaneous surface is mapped to the mean level). The stretching's
//! own time rate (k D ∂h/∂t) is second order and left out of ∂u/∂t. A steady current adds to
//! the velocity and nothing to the acceleration.

use nalgebra::{Matrix3, Vector3};

use super::{Sea, SeaPack, lane3, packed3, spectral_sum};
use crate::params::Stretching;
use crate::sea::regular::Wave;
use crate::simd::{F64x4, Lane, Lane4, Select, exp_neg, if_else, scaled, sin_cos_lanes};
use crate::trig::{BRANCHLESS_LIMIT, sin_cos};
use num_traits::Zero;

/// The sea's state at one point and time, with the water's acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowSample<T: Lane = f64> {
    /// Surface height h (m, NED).
    pub height: T,
    /// Water particle velocity at the point, inertial frame, current included (m/s).
    pub velocity: Vector3<T>,
    /// ∂u/∂t at the point, inertial frame (m/s²).
    pub acceleration: Vector3<T>,
}

impl<T: Lane> Select<T> for FlowSample<T> {
    #[inline(always)]
    fn select(m: T::Mask, a: Self, b: Self) -> Self {
        FlowSample {
            height: T::select(m, a.height, b.height),
            velocity: Select::select(m, a.velocity, b.velocity),
            acceleration: Select::select(m, a.acceleration, b.acceleration),
        }
    }
}

/// What the loads read of the water when an option needs more than [`Water::sample`]
/// (a supertrait of [`super::Water`]).
///
/// [`Water::sample`]: super::Water::sample
pub trait Flow<T: Lane> {
    /// Height, velocity and acceleration at `p` and `t`, with the sea's stretching.
    fn sample_flow(&self, p: &Vector3<T>, t: T) -> FlowSample<T>;
    /// Whether some sea here is not the paper's clamp (then velocities come from
    /// [`Flow::sample_flow`]).
    fn stretched(&self) -> bool;
}

impl<T: Lane> Wave<T> {
    /// [`Wave::sample`] with the water's acceleration; `wheeler` stretches the attenuation
    /// (else it is the clamp, and height and velocity are [`Wave::sample`]'s bits).
    #[inline(always)]
    pub fn sample_flow(&self, p: &Vector3<T>, t: T, wheeler: T::Mask) -> FlowSample<T> {
        let (s, c) = self.phase_at(p.x, t).sin_cos();
        let height = -self.amplitude * c;
        let depth = T::select(wheeler, p.z - height, p.z);
        let decay = (-self.wavenumber * depth.max(T::zero())).exp();
        let speed = self.amplitude * self.frequency * decay;
        let rate = speed * self.frequency;
        FlowSample {
            height,
            velocity: Vector3::new(speed * c, T::zero(), -speed * s),
            acceleration: Vector3::new(rate * s, T::zero(), rate * c),
        }
    }
}

/// A regular wave along its direction (see [`super::regular_sample`]), with acceleration.
#[inline(always)]
fn regular_flow<T: Lane>(
    wave: &Wave<T>,
    direction: (T, T),
    along_x: T::Mask,
    wheeler: T::Mask,
    p: &Vector3<T>,
    t: T,
) -> FlowSample<T> {
    if_else(
        along_x,
        #[inline(always)]
        || wave.sample_flow(p, t, wheeler),
        #[inline(always)]
        || {
            let (s, c) = direction;
            let along = Vector3::new(p.x * c + p.y * s, T::zero(), p.z);
            let mut w = wave.sample_flow(&along, t, wheeler);
            let (u, a) = (w.velocity.x, w.acceleration.x);
            w.velocity.x = u * c;
            w.velocity.y = u * s;
            w.acceleration.x = a * c;
            w.acceleration.y = a * s;
            w
        },
    )
}

/// The current added where it flows (as [`super::with_current`]).
#[inline(always)]
fn flow_with_current<T: Lane>(
    mut out: FlowSample<T>,
    current: &Vector3<T>,
    flowing: T::Mask,
) -> FlowSample<T> {
    out.velocity = Select::select(flowing, out.velocity + current, out.velocity);
    out
}

/// The spectral sum with acceleration: the ordinary sum's operations in the same order (so
/// that with the clamp its height and velocity are [`spectral_sum`]'s bits), plus the
/// acceleration's sums; with `wheeler` the attenuation's depth is measured from the total
/// surface height, summed first.
fn spectral_flow(
    c: &super::Components,
    p: &Vector3<f64>,
    t: f64,
    wheeler: bool,
    exact: bool,
) -> FlowSample {
    let (x, y, time) = (F64x4::splat(p.x), F64x4::splat(p.y), F64x4::splat(t));
    let depth = if wheeler {
        let h = spectral_sum(c, p, t, false, exact).height;
        (p.z - h).max(0.0)
    } else {
        p.z.max(0.0)
    };
    let depth = F64x4::splat(depth);
    let zero = F64x4::zero();
    let (mut elevation, mut vx, mut vy, mut vz) = (zero, zero, zero, zero);
    let (mut ax, mut ay, mut az) = (zero, zero, zero);
    for pack in &c.packs {
        let theta =
            F64x4(pack.kx) * x + F64x4(pack.ky) * y - F64x4(pack.omega) * time + F64x4(pack.phase);
        let (s, cs) = if exact {
            F64x4::from_lane_pairs(|l| sin_cos(theta.0[l]))
        } else {
            sin_cos_lanes(theta)
        };
        elevation += F64x4(pack.amplitude) * cs;
        let orbital = F64x4(pack.speed) * exp_neg(-F64x4(pack.k) * depth);
        let horizontal = orbital * cs;
        vx += horizontal * F64x4(pack.cos_dir);
        vy += horizontal * F64x4(pack.sin_dir);
        vz -= orbital * s;
        let rate = orbital * F64x4(pack.omega);
        let horizontal_rate = rate * s;
        ax += horizontal_rate * F64x4(pack.cos_dir);
        ay += horizontal_rate * F64x4(pack.sin_dir);
        az += rate * cs;
    }
    let sum = |v: F64x4| (v.0[0] + v.0[1]) + (v.0[2] + v.0[3]);
    FlowSample {
        height: -sum(elevation),
        velocity: Vector3::new(sum(vx), sum(vy), sum(vz)),
        acceleration: Vector3::new(sum(ax), sum(ay), sum(az)),
    }
}

impl Sea {
    /// Whether this sea stretches with Wheeler's rule.
    fn wheeler(&self) -> bool {
        self.params.stretching == Stretching::Wheeler
    }

    /// Height, velocity (current included) and acceleration at `p` and `t`, with this sea's
    /// stretching.
    pub fn sample_flow(&self, p: &Vector3<f64>, t: f64) -> FlowSample {
        let out = if self.params.kind.is_spectral() {
            let c = &self.components;
            let bound = c.max_wavenumber * (p.x.abs() + p.y.abs())
                + c.max_frequency * t.abs()
                + 2.0 * std::f64::consts::PI;
            spectral_flow(c, p, t, self.wheeler(), bound >= BRANCHLESS_LIMIT)
        } else {
            regular_flow(
                &self.regular,
                self.direction,
                self.along_x,
                self.wheeler(),
                p,
                t,
            )
        };
        flow_with_current(out, &self.current.velocity, self.current.is_flowing())
    }
}

impl Flow<f64> for Sea {
    #[inline]
    fn sample_flow(&self, p: &Vector3<f64>, t: f64) -> FlowSample {
        Sea::sample_flow(self, p, t)
    }
    #[inline(always)]
    fn stretched(&self) -> bool {
        self.wheeler()
    }
}

impl<L: Lane4> Flow<L> for SeaPack<'_, L> {
    fn sample_flow(&self, p: &Vector3<L>, t: L) -> FlowSample<L> {
        // The regular pack serves the lanes' flow only when every lane's sea is regular (a
        // pack may mix regular and spectral seas); otherwise lane by lane.
        let all_regular = self.seas.iter().all(|s| !s.params.kind.is_spectral());
        if let (true, Some((wave, direction, along_x))) = (all_regular, &self.regular) {
            let wheeler = L::mask_from_array(self.seas.map(|s| s.wheeler()));
            let out = regular_flow(wave, *direction, *along_x, wheeler, p, t);
            return flow_with_current(out, &self.current, self.flowing);
        }
        let t = t.to_array();
        let w: [FlowSample; 4] =
            std::array::from_fn(|l| self.seas[l].sample_flow(&lane3(p, l), t[l]));
        FlowSample {
            height: L::from_array(w.map(|s| s.height)),
            velocity: packed3(&w, |s| s.velocity),
            acceleration: packed3(&w, |s| s.acceleration),
        }
    }
    fn stretched(&self) -> bool {
        self.seas.iter().any(|s| s.wheeler())
    }
}

/// The water near a point: its flow there and the flow's first derivatives in space, for a
/// vehicle that reads the water at several points close together (the tethered glider's
/// `water = "local"`, docs/model.md §9): near `p`, h(p + d) ≈ h + s · (d_x, d_y) and
/// u(p + d) ≈ u + G d. The attenuation is the clamp's (e^{−k max(z, 0)}; the vehicles that
/// read this refuse Wheeler stretching); the current adds to the velocity, not to G.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFlow<T: Lane = f64> {
    /// Height, velocity and acceleration at the point.
    pub flow: FlowSample<T>,
    /// s = (∂h/∂x, ∂h/∂y), the surface's slope above the point.
    pub slope: [T; 2],
    /// C = (∂²h/∂x², ∂²h/∂x∂y, ∂²h/∂y²), its curvature.
    pub curvature: [T; 3],
    /// ∂h/∂t, the surface's rate above the point (m/s).
    pub rate: T,
    /// ∂²h/∂t² (m/s²).
    pub rate2: T,
    /// ∂s/∂t, the slope's rate (1/s).
    pub slope_rate: [T; 2],
    /// ∂a/∂t, the acceleration's rate (m/s³).
    pub jerk: Vector3<T>,
    /// G, the velocity's gradient: G_ij = ∂u_i/∂x_j (symmetric and trace-free below the mean
    /// level, the flow being irrotational and incompressible; its z column is 0 above it).
    pub gradient: Matrix3<T>,
}

impl<T: Lane> LocalFlow<T> {
    /// The surface height above `p + d` to second order (m): a float's columns a metre
    /// apart see waves a few metres long, which the slope alone would not average out.
    #[inline(always)]
    pub fn height_at(&self, d: &Vector3<T>) -> T {
        let [cxx, cxy, cyy] = self.curvature;
        self.flow.height
            + self.slope[0] * d.x
            + self.slope[1] * d.y
            + T::splat(0.5) * (cxx * d.x * d.x + cyy * d.y * d.y)
            + cxy * d.x * d.y
    }

    /// The water's velocity at `p + d` to first order (m/s, current included).
    #[inline(always)]
    pub fn velocity_at(&self, d: &Vector3<T>) -> Vector3<T> {
        self.flow.velocity + crate::simd::mat_vec(&self.gradient, d)
    }

    /// The local flow at `p + d` and `τ` seconds later, from this one: the height to second
    /// order in d and τ, the velocity to first order in d and second in τ, the acceleration
    /// and the slope to first order in both; the curvature, the gradient and the rates held.
    #[inline(always)]
    pub fn shifted(&self, d: &Vector3<T>, tau: T) -> LocalFlow<T> {
        let [cxx, cxy, cyy] = self.curvature;
        let a = &self.flow.acceleration;
        let half = T::splat(0.5) * tau * tau;
        LocalFlow {
            flow: FlowSample {
                height: self.height_at(d) + self.rate * tau + self.rate2 * half,
                velocity: self.velocity_at(d) + scaled(a, tau) + scaled(&self.jerk, half),
                acceleration: a + scaled(&self.jerk, tau),
            },
            slope: [
                self.slope[0] + cxx * d.x + cxy * d.y + self.slope_rate[0] * tau,
                self.slope[1] + cxy * d.x + cyy * d.y + self.slope_rate[1] * tau,
            ],
            ..*self
        }
    }
}

/// A pair chosen per lane.
#[inline(always)]
fn pick2<T: Lane>(m: T::Mask, x: [T; 2], y: [T; 2]) -> [T; 2] {
    [T::select(m, x[0], y[0]), T::select(m, x[1], y[1])]
}

impl<T: Lane> Select<T> for LocalFlow<T> {
    #[inline(always)]
    fn select(m: T::Mask, a: Self, b: Self) -> Self {
        LocalFlow {
            flow: Select::select(m, a.flow, b.flow),
            slope: pick2(m, a.slope, b.slope),
            curvature: [
                T::select(m, a.curvature[0], b.curvature[0]),
                T::select(m, a.curvature[1], b.curvature[1]),
                T::select(m, a.curvature[2], b.curvature[2]),
            ],
            rate: T::select(m, a.rate, b.rate),
            rate2: T::select(m, a.rate2, b.rate2),
            slope_rate: pick2(m, a.slope_rate, b.slope_rate),
            jerk: Select::select(m, a.jerk, b.jerk),
            gradient: Select::select(m, a.gradient, b.gradient),
        }
    }
}

crate::simd::pack_fields!(FlowSample {
    height,
    velocity,
    acceleration
});

crate::simd::pack_fields!(LocalFlow {
    flow,
    slope,
    curvature,
    rate,
    rate2,
    slope_rate,
    jerk,
    gradient
});

/// The sums over the components that make a [`LocalFlow`]: for one env four components at a
/// time in lanes (`S` = [`F64x4`], the lanes added in a fixed order at the end), or for a pack
/// of envs one accumulator per component residue j mod 4, each lane its own env's
/// (`S` the pack's lane type, the four added in the same order).
#[derive(Debug, Clone, Copy)]
struct LocalSums<S: Lane> {
    elevation: S,
    velocity: [S; 3],
    acceleration: [S; 3],
    slope: [S; 2],
    curvature: [S; 3],
    rate: S,
    rate2: S,
    slope_rate: [S; 2],
    jerk: [S; 3],
    /// ∂u_x/∂x, ∂u_x/∂y, ∂u_y/∂y, ∂u_z/∂x, ∂u_z/∂y.
    gradient: [S; 5],
}

impl<S: Lane> Default for LocalSums<S> {
    fn default() -> Self {
        let z = S::zero();
        LocalSums {
            elevation: z,
            velocity: [z; 3],
            acceleration: [z; 3],
            slope: [z; 2],
            curvature: [z; 3],
            rate: z,
            rate2: z,
            slope_rate: [z; 2],
            jerk: [z; 3],
            gradient: [z; 5],
        }
    }
}

impl<S: Lane> LocalSums<S> {
    /// Every field of `self` and `o` through `f`, field by field.
    #[inline(always)]
    fn zip_with(&self, o: &Self, f: impl Fn(S, S) -> S) -> Self {
        fn each<S: Copy, const N: usize>(a: [S; N], b: [S; N], f: &impl Fn(S, S) -> S) -> [S; N] {
            std::array::from_fn(|i| f(a[i], b[i]))
        }
        LocalSums {
            elevation: f(self.elevation, o.elevation),
            velocity: each(self.velocity, o.velocity, &f),
            acceleration: each(self.acceleration, o.acceleration, &f),
            slope: each(self.slope, o.slope, &f),
            curvature: each(self.curvature, o.curvature, &f),
            rate: f(self.rate, o.rate),
            rate2: f(self.rate2, o.rate2),
            slope_rate: each(self.slope_rate, o.slope_rate, &f),
            jerk: each(self.jerk, o.jerk, &f),
            gradient: each(self.gradient, o.gradient, &f),
        }
    }
}

/// Four components (or one, the others zero) of one env, or one component of each env of a
/// pack: amplitude a, `speed` = a ω, ω, the wavenumber vector (k_x, k_y), the direction
/// (cos β, sin β).
#[derive(Debug, Clone, Copy)]
struct Components4<S: Lane> {
    amplitude: S,
    speed: S,
    omega: S,
    kx: S,
    ky: S,
    cos_dir: S,
    sin_dir: S,
}

impl<S: Lane> LocalSums<S> {
    /// Four components' parts, with (sin θ, cos θ) of their phases and their attenuation at
    /// the point.
    #[inline(always)]
    fn add(&mut self, c: &Components4<S>, s: S, cs: S, decay: S) {
        let fall = c.amplitude * cs;
        self.elevation += fall;
        let rise = c.amplitude * s;
        self.rate -= c.speed * s;
        self.slope[0] += rise * c.kx;
        self.slope[1] += rise * c.ky;
        let (fx, fy) = (fall * c.kx, fall * c.ky);
        self.curvature[0] += fx * c.kx;
        self.curvature[1] += fx * c.ky;
        self.curvature[2] += fy * c.ky;
        self.rate2 += fall * c.omega * c.omega;
        self.slope_rate[0] -= fx * c.omega;
        self.slope_rate[1] -= fy * c.omega;
        let orbital = c.speed * decay;
        let (oc, os) = (orbital * cs, orbital * s);
        self.velocity[0] += oc * c.cos_dir;
        self.velocity[1] += oc * c.sin_dir;
        self.velocity[2] -= os;
        let rate = orbital * c.omega;
        let horizontal_rate = rate * s;
        self.acceleration[0] += horizontal_rate * c.cos_dir;
        self.acceleration[1] += horizontal_rate * c.sin_dir;
        self.acceleration[2] += rate * cs;
        // ∂a/∂t = −ω² u per component.
        let w2 = c.omega * c.omega;
        let (jc, js) = (oc * w2, os * w2);
        self.jerk[0] -= jc * c.cos_dir;
        self.jerk[1] -= jc * c.sin_dir;
        self.jerk[2] += js;
        let (osx, osy) = (os * c.cos_dir, os * c.sin_dir);
        self.gradient[0] -= osx * c.kx;
        self.gradient[1] -= osx * c.ky;
        self.gradient[2] -= osy * c.ky;
        self.gradient[3] -= oc * c.kx;
        self.gradient[4] -= oc * c.ky;
    }
}

impl LocalSums<F64x4> {
    /// The local flow these sums make; `below`: the point is below the mean level.
    fn finish(&self, below: bool) -> LocalFlow {
        flow_of(self, below, |v: F64x4| {
            (v.0[0] + v.0[1]) + (v.0[2] + v.0[3])
        })
    }
}

/// The local flow of summed `sums` (each field's total read by `total`); `below`: the point
/// is below the mean level (there ∂u/∂z = −k u per component, which closes G by symmetry and
/// ∇·u = 0).
#[inline(always)]
fn flow_of<S: Lane, T: Lane>(
    sums: &LocalSums<S>,
    below: T::Mask,
    total: impl Fn(S) -> T,
) -> LocalFlow<T> {
    let g = sums.gradient.map(&total);
    let [vx, vy, vz] = sums.velocity.map(&total);
    let [ax, ay, az] = sums.acceleration.map(&total);
    let z = T::zero();
    let closed = Matrix3::new(
        g[0],
        g[1],
        g[3],
        g[1],
        g[2],
        g[4],
        g[3],
        g[4],
        -(g[0] + g[2]),
    );
    let open = Matrix3::new(g[0], g[1], z, g[1], g[2], z, g[3], g[4], z);
    LocalFlow {
        flow: FlowSample {
            height: -total(sums.elevation),
            velocity: Vector3::new(vx, vy, vz),
            acceleration: Vector3::new(ax, ay, az),
        },
        slope: sums.slope.map(&total),
        curvature: sums.curvature.map(&total),
        rate: total(sums.rate),
        rate2: total(sums.rate2),
        slope_rate: sums.slope_rate.map(&total),
        jerk: Vector3::from(sums.jerk.map(&total)),
        gradient: Select::select(below, closed, open),
    }
}

/// The local flow at `p`, `t` in every lane of a pack whose seas are all spectral (`s`),
/// current not included: each lane bitwise its own env's [`Sea::local_flow`] before the
/// current (component j into accumulator j mod 4, the packs of four in turn, a lane's padded
/// last pack added as its own sum adds it, a lane whose sea has fewer packs kept by a select,
/// the four accumulators added as (s₀ + s₁) + (s₂ + s₃)).
#[inline(always)]
pub(crate) fn local_flow_lanes<L: Lane4>(
    s: &super::lanes::SpectralPack<'_, L>,
    p: &Vector3<L>,
    t: L,
) -> LocalFlow<L> {
    use super::lanes::{exact_lanes, live_lanes, sin_cos_masked};
    let exact = exact_lanes(s, p, t);
    let any_exact = L::any(exact);
    let depth = p.z.max(L::zero());
    let mut acc = [LocalSums::<L>::default(); WIDTH_SUMS];
    for g in 0..s.packs {
        let live = live_lanes::<L>(&s.lane_packs, g);
        let all = L::all(live);
        let group = &s.table[g * WIDTH_SUMS..(g + 1) * WIDTH_SUMS];
        for (a, c) in acc.iter_mut().zip(group) {
            let v = L::from_array;
            let theta = v(c.kx) * p.x + v(c.ky) * p.y - v(c.omega) * t + v(c.phase);
            let (sin, cos) = sin_cos_masked(theta, exact, any_exact);
            let four = Components4 {
                amplitude: v(c.amplitude),
                speed: v(c.speed),
                omega: v(c.omega),
                kx: v(c.kx),
                ky: v(c.ky),
                cos_dir: v(c.cos_dir),
                sin_dir: v(c.sin_dir),
            };
            let decay = exp_neg(-v(c.k) * depth);
            if all {
                a.add(&four, sin, cos, decay);
            } else {
                let mut next = *a;
                next.add(&four, sin, cos, decay);
                *a = next.zip_with(a, |n, o| L::select(live, n, o));
            }
        }
    }
    let [a0, a1, a2, a3] = acc;
    let total = a0
        .zip_with(&a1, |x, y| x + y)
        .zip_with(&a2.zip_with(&a3, |x, y| x + y), |x, y| x + y);
    flow_of(&total, p.z.gt(L::zero()), |v| v)
}

/// Accumulators of a pack's local sum: one per component residue mod 4.
const WIDTH_SUMS: usize = crate::simd::WIDTH;

impl Sea {
    /// The water near `p` at `t` ([`LocalFlow`]): one pass over the components, each one's
    /// sin/cos and attenuation computed once (as [`Sea::sample_flow`] costs), so that a
    /// vehicle reading the water at n nearby points pays for one sample, not n.
    pub fn local_flow(&self, p: &Vector3<f64>, t: f64) -> LocalFlow {
        let depth = F64x4::splat(p.z.max(0.0));
        let mut sums = LocalSums::default();
        if self.params.kind.is_spectral() {
            let c = &self.components;
            let bound = c.max_wavenumber * (p.x.abs() + p.y.abs())
                + c.max_frequency * t.abs()
                + 2.0 * std::f64::consts::PI;
            let exact = bound >= BRANCHLESS_LIMIT;
            let (x, y, time) = (F64x4::splat(p.x), F64x4::splat(p.y), F64x4::splat(t));
            for pack in &c.packs {
                let theta = F64x4(pack.kx) * x + F64x4(pack.ky) * y - F64x4(pack.omega) * time
                    + F64x4(pack.phase);
                let (s, cs) = if exact {
                    F64x4::from_lane_pairs(|l| sin_cos(theta.0[l]))
                } else {
                    sin_cos_lanes(theta)
                };
                let four = Components4 {
                    amplitude: F64x4(pack.amplitude),
                    speed: F64x4(pack.speed),
                    omega: F64x4(pack.omega),
                    kx: F64x4(pack.kx),
                    ky: F64x4(pack.ky),
                    cos_dir: F64x4(pack.cos_dir),
                    sin_dir: F64x4(pack.sin_dir),
                };
                sums.add(&four, s, cs, exp_neg(-F64x4(pack.k) * depth));
            }
        } else {
            let w = &self.regular;
            let (sin_dir, cos_dir) = self.direction;
            let along = if self.along_x {
                p.x
            } else {
                p.x * cos_dir + p.y * sin_dir
            };
            let (s, c) = w.phase_at(along, t).sin_cos();
            let k = w.wavenumber;
            let one = |v: f64| F64x4([v, 0.0, 0.0, 0.0]);
            let four = Components4 {
                amplitude: one(w.amplitude),
                speed: one(w.amplitude * w.frequency),
                omega: one(w.frequency),
                kx: one(k * cos_dir),
                ky: one(k * sin_dir),
                cos_dir: one(cos_dir),
                sin_dir: one(sin_dir),
            };
            sums.add(&four, one(s), one(c), one((-k * p.z.max(0.0)).exp()));
        }
        let mut out = sums.finish(p.z > 0.0);
        if self.current.is_flowing() {
            out.flow.velocity += self.current.velocity;
        }
        out
    }
}
