//! The lane kernel: [`step_pack`] steps up to four simulators at once, one env per lane
//! ([`step_tethered_pack`] four tethered gliders), on the best instruction set this CPU has,
//! picked once at run time:
//!
//! - [`Isa::Avx2`]: the generic physics on `avx2::Avx4`, a lane type whose operations are
//!   the AVX instructions themselves (four lanes in one 256-bit register), with the pack step
//!   and the derivative compiled with AVX2 (x86-64 CPUs since 2013);
//! - [`Isa::Portable`]: the same on [`F64x4`] (`wide`'s vectors), compiled for the
//!   build's baseline target (on x86-64, SSE2: two lanes per instruction); used everywhere
//!   else.
//!
//! Both are bitwise the scalar path in every lane (module [`super`] says why; FMA is never
//! enabled, so no multiply–add is fused). `WAVEGLIDER_ISA=portable` in the environment forces
//! the portable build (for comparison runs).
//!
//! # Safety
//!
//! This is the crate's only module with `unsafe`. Its one invariant: AVX instructions run
//! only after `is_x86_feature_detected!("avx2")` returned true in this process. They are
//! inside `avx2`: the operations of `Avx4` (values of that type are created only inside
//! the AVX2 pack step) and its `#[target_feature(enable = "avx2")]` functions. The only
//! ways in, `avx2::run`, `avx2::step`, `avx2::split_step`, `avx2::run_tethered` and
//! `avx2::tethered_step`, assert the CPU check before they call them, and the kernel selects
//! them only when the check holds.
#![allow(unsafe_code)]

use crate::integrator::rk4::rk4_lanes;
use crate::model::Physics;
use crate::sea::SeaPack;
pub use crate::sim::PackResults;
use crate::sim::{Simulator, step_pack_with};
use crate::vehicle::paper::coords::Coordinates;
use crate::vehicle::paper::stage::{Actuators, PackSteps, derivative_pack, rk4_split_pack};
use crate::vehicle::tethered::water::{NearWaterPack, PackSeas};
use crate::vehicle::tethered::{self, TetheredSimulator};

use super::{F64x4, Mask4, WIDTH};

/// An instruction set the lane kernel is compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// The build's baseline target.
    Portable,
    /// x86-64 with AVX2.
    Avx2,
}

impl Isa {
    /// Its name (`"portable"`, `"avx2"`).
    pub fn name(self) -> &'static str {
        match self {
            Isa::Portable => "portable",
            Isa::Avx2 => "avx2",
        }
    }

    /// True when this CPU can run it.
    pub fn available(self) -> bool {
        match self {
            Isa::Portable => true,
            Isa::Avx2 => avx2_detected(),
        }
    }
}

#[cfg(target_arch = "x86_64")]
fn avx2_detected() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}

#[cfg(not(target_arch = "x86_64"))]
fn avx2_detected() -> bool {
    false
}

/// The instruction set [`step_pack`] uses: the best available, unless `WAVEGLIDER_ISA=portable`.
pub fn selected() -> Isa {
    static SELECTED: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
    *SELECTED.get_or_init(|| {
        let forced = std::env::var("WAVEGLIDER_ISA").ok();
        if forced.as_deref() != Some("portable") && Isa::Avx2.available() {
            Isa::Avx2
        } else {
            Isa::Portable
        }
    })
}

/// Envs per pack.
pub const LANES: usize = WIDTH;

/// Steps each present simulator `n` physics steps, packed in lanes, on [`selected`]'s
/// instruction set. Each lane's result and final state are bitwise those of
/// [`Simulator::step`]`(n)` on that simulator alone.
pub fn step_pack(sims: &mut [Option<&mut Simulator>; WIDTH], n: usize) -> PackResults {
    step_pack_on(selected(), sims, n).expect("the selected instruction set is available")
}

/// [`step_pack`] on a given instruction set; None when this CPU cannot run it.
pub fn step_pack_on(
    isa: Isa,
    sims: &mut [Option<&mut Simulator>; WIDTH],
    n: usize,
) -> Option<PackResults> {
    match isa {
        Isa::Portable => Some(portable_run(sims, n)),
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 if avx2_detected() => Some(avx2::run(sims, n)),
        Isa::Avx2 => None,
    }
}

/// Steps each present tethered glider `n` physics steps, packed in lanes, on [`selected`]'s
/// instruction set. Each lane's result and final state are bitwise those of
/// [`TetheredSimulator::step`]`(n)` on that glider alone.
pub fn step_tethered_pack(
    sims: &mut [Option<&mut TetheredSimulator>; WIDTH],
    n: usize,
) -> PackResults {
    step_tethered_pack_on(selected(), sims, n).expect("the selected instruction set is available")
}

/// [`step_tethered_pack`] on a given instruction set; None when this CPU cannot run it.
pub fn step_tethered_pack_on(
    isa: Isa,
    sims: &mut [Option<&mut TetheredSimulator>; WIDTH],
    n: usize,
) -> Option<PackResults> {
    match isa {
        Isa::Portable => Some(portable_run_tethered(sims, n)),
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 if avx2_detected() => Some(avx2::run_tethered(sims, n)),
        Isa::Avx2 => None,
    }
}

/// The baseline build of the tethered glider's pack step.
#[inline(never)]
fn portable_run_tethered(
    sims: &mut [Option<&mut TetheredSimulator>; WIDTH],
    n: usize,
) -> PackResults {
    tethered::step_pack_with::<F64x4>(sims, n, portable_tethered_step)
}

/// The baseline build of the tethered glider's physics step.
#[inline(never)]
fn portable_tethered_step(
    ph: &tethered::physics::Physics,
    seas: &PackSeas<'_, F64x4>,
    t: F64x4,
    y: &tethered::Coordinates<F64x4>,
    h: F64x4,
    a: &tethered::Actuators<F64x4>,
) -> (tethered::Coordinates<F64x4>, Mask4) {
    let near = NearWaterPack::new(seas, ph, t, y);
    rk4_lanes(t, y, h, |t, y| {
        portable_tethered_derivative(ph, &near, t, y, a)
    })
}

/// The baseline build of the tethered glider's derivative.
#[inline(never)]
fn portable_tethered_derivative(
    ph: &tethered::physics::Physics,
    near: &NearWaterPack<'_, F64x4>,
    t: F64x4,
    y: &tethered::Coordinates<F64x4>,
    a: &tethered::Actuators<F64x4>,
) -> (tethered::Coordinates<F64x4>, Mask4) {
    let (dy, ok, _) = tethered::physics::derivative(ph, near, t, y, a);
    (dy, ok)
}

/// The baseline build of the pack step.
#[inline(never)]
fn portable_run(sims: &mut [Option<&mut Simulator>; WIDTH], n: usize) -> PackResults {
    let steps = PackSteps {
        rk4: portable_step,
        rk4_split: portable_split_step,
    };
    step_pack_with::<F64x4>(sims, n, steps)
}

/// The baseline build of the derivative (the whole one, or without `STOPS` `rk4-split`'s
/// slow part).
#[inline(never)]
fn portable_derivative<const STOPS: bool>(
    model: &Physics<F64x4>,
    sea: &SeaPack<'_, F64x4>,
    t: F64x4,
    y: &Coordinates<F64x4>,
    actuators: &Actuators<F64x4>,
) -> (Coordinates<F64x4>, Mask4) {
    derivative_pack::<F64x4, STOPS>(model, sea, t, y, actuators)
}

/// The baseline build of the `rk4-split` physics step.
fn portable_split_step(
    model: &Physics<F64x4>,
    sea: &SeaPack<'_, F64x4>,
    t: F64x4,
    y: &Coordinates<F64x4>,
    h: F64x4,
    actuators: &Actuators<F64x4>,
) -> (Coordinates<F64x4>, Mask4) {
    rk4_split_pack(model, t, y, h, actuators, |t, y| {
        portable_derivative::<false>(model, sea, t, y, actuators)
    })
}

/// The baseline build of the physics step.
fn portable_step(
    model: &Physics<F64x4>,
    sea: &SeaPack<'_, F64x4>,
    t: F64x4,
    y: &Coordinates<F64x4>,
    h: F64x4,
    actuators: &Actuators<F64x4>,
) -> (Coordinates<F64x4>, Mask4) {
    rk4_lanes(t, y, h, |t, y| {
        portable_derivative::<true>(model, sea, t, y, actuators)
    })
}

/// The AVX2 build: [`avx2::Avx4`], four lanes in one 256-bit register, whose operations are
/// the AVX instructions themselves, and the step and derivative compiled with AVX2.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::*;
    use std::ops::{
        Add, AddAssign, BitAnd, BitOr, Div, DivAssign, Mul, MulAssign, Neg, Not, Sub, SubAssign,
    };

    use num_traits::{One, Zero};

    use super::{
        Coordinates, NearWaterPack, PackResults, PackSeas, Simulator, TetheredSimulator,
        avx2_detected, step_pack_with, tethered,
    };
    use crate::integrator::rk4::rk4_lanes;
    use crate::model::Physics;
    use crate::sea::SeaPack;
    use crate::simd::{Lane, Lane4, WIDTH};
    use crate::vehicle::paper::stage::{Actuators, PackSteps, derivative_pack, rk4_split_pack};

    /// Four f64 lanes in an AVX register. Every operation is the IEEE operation per lane
    /// (add, sub, mul, div, sqrt are correctly rounded; negation and |x| only touch the sign
    /// bit, as the scalar ones do); `max`, `min`, `clamp`, `signum`, `exp` and the rest go
    /// lane by lane through the scalar functions.
    ///
    /// # Safety
    /// Its operations execute AVX instructions, so values of this type exist only inside
    /// [`step`], which the kernel calls after checking the CPU for AVX2.
    #[derive(Clone, Copy)]
    pub struct Avx4(__m256d);

    /// A truth value per lane: all ones or all zeros, as the AVX comparisons give.
    #[derive(Clone, Copy)]
    pub struct AvxMask(__m256d);

    impl std::fmt::Debug for Avx4 {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            self.to_array().fmt(f)
        }
    }

    impl std::fmt::Debug for AvxMask {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            <Avx4 as Lane4>::mask_to_array(*self).fmt(f)
        }
    }

    impl PartialEq for Avx4 {
        fn eq(&self, other: &Self) -> bool {
            self.to_array() == other.to_array()
        }
    }

    macro_rules! binary {
        ($trait:ident, $f:ident, $assign:ident, $af:ident, $intrinsic:ident) => {
            impl $trait for Avx4 {
                type Output = Avx4;
                #[inline(always)]
                fn $f(self, o: Avx4) -> Avx4 {
                    // SAFETY: see `Avx4`.
                    Avx4(unsafe { $intrinsic(self.0, o.0) })
                }
            }
            impl $assign for Avx4 {
                #[inline(always)]
                fn $af(&mut self, o: Avx4) {
                    *self = $trait::$f(*self, o);
                }
            }
        };
    }

    binary!(Add, add, AddAssign, add_assign, _mm256_add_pd);
    binary!(Sub, sub, SubAssign, sub_assign, _mm256_sub_pd);
    binary!(Mul, mul, MulAssign, mul_assign, _mm256_mul_pd);
    binary!(Div, div, DivAssign, div_assign, _mm256_div_pd);

    impl Neg for Avx4 {
        type Output = Avx4;
        #[inline(always)]
        fn neg(self) -> Avx4 {
            // SAFETY: see `Avx4`. −x flips the sign bit, as f64's negation does.
            Avx4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }

    impl Zero for Avx4 {
        #[inline(always)]
        fn zero() -> Self {
            Avx4::splat(0.0)
        }
        fn is_zero(&self) -> bool {
            self.to_array().iter().all(|v| *v == 0.0)
        }
    }

    impl One for Avx4 {
        #[inline(always)]
        fn one() -> Self {
            Avx4::splat(1.0)
        }
    }

    impl BitAnd for AvxMask {
        type Output = AvxMask;
        #[inline(always)]
        fn bitand(self, o: AvxMask) -> AvxMask {
            // SAFETY: see `Avx4`.
            AvxMask(unsafe { _mm256_and_pd(self.0, o.0) })
        }
    }

    impl BitOr for AvxMask {
        type Output = AvxMask;
        #[inline(always)]
        fn bitor(self, o: AvxMask) -> AvxMask {
            // SAFETY: see `Avx4`.
            AvxMask(unsafe { _mm256_or_pd(self.0, o.0) })
        }
    }

    impl Not for AvxMask {
        type Output = AvxMask;
        #[inline(always)]
        fn not(self) -> AvxMask {
            // SAFETY: see `Avx4`.
            AvxMask(unsafe { _mm256_xor_pd(self.0, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))) })
        }
    }

    impl Avx4 {
        #[inline(always)]
        fn bits(m: AvxMask) -> i32 {
            // SAFETY: see `Avx4`.
            unsafe { _mm256_movemask_pd(m.0) }
        }
    }

    impl Lane4 for Avx4 {
        #[inline(always)]
        fn from_array(a: [f64; WIDTH]) -> Self {
            // SAFETY: see `Avx4`; an unaligned load of four f64.
            Avx4(unsafe { _mm256_loadu_pd(a.as_ptr()) })
        }
        #[inline(always)]
        fn to_array(self) -> [f64; WIDTH] {
            let mut out = [0.0; WIDTH];
            // SAFETY: see `Avx4`; an unaligned store of four f64.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        #[inline(always)]
        fn mask_from_array(a: [bool; WIDTH]) -> AvxMask {
            let l = |b: bool| -i64::from(b);
            // SAFETY: see `Avx4`.
            AvxMask(unsafe {
                _mm256_castsi256_pd(_mm256_set_epi64x(l(a[3]), l(a[2]), l(a[1]), l(a[0])))
            })
        }
        #[inline(always)]
        fn mask_to_array(m: AvxMask) -> [bool; WIDTH] {
            let b = Avx4::bits(m);
            [b & 1 != 0, b & 2 != 0, b & 4 != 0, b & 8 != 0]
        }
    }

    impl Lane for Avx4 {
        type Mask = AvxMask;
        #[inline(always)]
        fn splat(v: f64) -> Self {
            // SAFETY: see `Avx4`.
            Avx4(unsafe { _mm256_set1_pd(v) })
        }
        #[inline(always)]
        fn lane(self, i: usize) -> f64 {
            self.to_array()[i]
        }
        #[inline(always)]
        fn from_lanes(mut f: impl FnMut(usize) -> f64) -> Self {
            Avx4::from_array([f(0), f(1), f(2), f(3)])
        }
        #[inline(always)]
        fn mask_from_lanes(mut f: impl FnMut(usize) -> bool) -> AvxMask {
            Avx4::mask_from_array([f(0), f(1), f(2), f(3)])
        }
        #[inline(always)]
        fn from_lane_pairs(mut f: impl FnMut(usize) -> (f64, f64)) -> (Self, Self) {
            let p = [f(0), f(1), f(2), f(3)];
            (
                Avx4::from_array(p.map(|v| v.0)),
                Avx4::from_array(p.map(|v| v.1)),
            )
        }
        #[inline(always)]
        fn map(self, f: impl Fn(f64) -> f64) -> Self {
            let a = self.to_array();
            Avx4::from_array([f(a[0]), f(a[1]), f(a[2]), f(a[3])])
        }
        #[inline(always)]
        fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
            let (a, b) = (self.to_array(), o.to_array());
            Avx4::from_array([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            // SAFETY: see `Avx4`. The root is correctly rounded, as f64::sqrt.
            Avx4(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            // SAFETY: see `Avx4`. Clears the sign bit, as f64::abs.
            Avx4(unsafe {
                _mm256_and_pd(self.0, _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX)))
            })
        }
        #[inline(always)]
        fn lt(self, other: Self) -> AvxMask {
            // SAFETY: see `Avx4`. Ordered and quiet: false for NaN, as `<`.
            AvxMask(unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn le(self, other: Self) -> AvxMask {
            // SAFETY: see `Avx4`.
            AvxMask(unsafe { _mm256_cmp_pd::<_CMP_LE_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn ge(self, other: Self) -> AvxMask {
            // SAFETY: see `Avx4`.
            AvxMask(unsafe { _mm256_cmp_pd::<_CMP_GE_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn eq_mask(self, other: Self) -> AvxMask {
            // SAFETY: see `Avx4`.
            AvxMask(unsafe { _mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn select(mask: AvxMask, a: Self, b: Self) -> Self {
            // SAFETY: see `Avx4`. Takes `a` where the mask lane is all ones.
            Avx4(unsafe { _mm256_blendv_pd(b.0, a.0, mask.0) })
        }
        #[inline(always)]
        fn all(mask: AvxMask) -> bool {
            Avx4::bits(mask) == 0b1111
        }
        #[inline(always)]
        fn any(mask: AvxMask) -> bool {
            Avx4::bits(mask) != 0
        }
        #[inline(always)]
        fn bit_set<const B: u32>(self) -> AvxMask {
            // SAFETY: see `Avx4`. (bits & 2^B) == 2^B per 64-bit lane: all ones where set.
            AvxMask(unsafe {
                let bit = _mm256_set1_epi64x(1i64 << B);
                let masked = _mm256_and_si256(_mm256_castpd_si256(self.0), bit);
                _mm256_castsi256_pd(_mm256_cmpeq_epi64(masked, bit))
            })
        }
        #[inline(always)]
        fn pow2_of_shifted(self) -> Self {
            // SAFETY: see `Avx4`. The scalar form's wrapping integer operations per lane:
            // ((bits − ROUND_SHIFT's bits) + 1023) << 52.
            Avx4(unsafe {
                let shift = crate::trig::sin_cos::ROUND_SHIFT.to_bits() as i64;
                let n = _mm256_sub_epi64(_mm256_castpd_si256(self.0), _mm256_set1_epi64x(shift));
                let e = _mm256_add_epi64(n, _mm256_set1_epi64x(1023));
                _mm256_castsi256_pd(_mm256_slli_epi64::<52>(e))
            })
        }
    }

    /// The derivative compiled with AVX2 (the whole one, or without `STOPS` `rk4-split`'s
    /// slow part).
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    unsafe fn derivative<const STOPS: bool>(
        model: &Physics<Avx4>,
        sea: &SeaPack<'_, Avx4>,
        t: Avx4,
        y: &Coordinates<Avx4>,
        actuators: &Actuators<Avx4>,
    ) -> (Coordinates<Avx4>, AvxMask) {
        derivative_pack::<Avx4, STOPS>(model, sea, t, y, actuators)
    }

    /// The physics step compiled with AVX2 (RK4 around [`derivative`]).
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    unsafe fn step_avx2(
        model: &Physics<Avx4>,
        sea: &SeaPack<'_, Avx4>,
        t: Avx4,
        y: &Coordinates<Avx4>,
        h: Avx4,
        actuators: &Actuators<Avx4>,
    ) -> (Coordinates<Avx4>, AvxMask) {
        rk4_lanes(t, y, h, |t, y| {
            // SAFETY: this runs inside `step_avx2`, whose caller guarantees AVX2.
            unsafe { derivative::<true>(model, sea, t, y, actuators) }
        })
    }

    /// The `rk4-split` physics step compiled with AVX2 (around [`derivative`]'s slow part).
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    unsafe fn split_step_avx2(
        model: &Physics<Avx4>,
        sea: &SeaPack<'_, Avx4>,
        t: Avx4,
        y: &Coordinates<Avx4>,
        h: Avx4,
        actuators: &Actuators<Avx4>,
    ) -> (Coordinates<Avx4>, AvxMask) {
        rk4_split_pack(model, t, y, h, actuators, |t, y| {
            // SAFETY: this runs inside `split_step_avx2`, whose caller guarantees AVX2.
            unsafe { derivative::<false>(model, sea, t, y, actuators) }
        })
    }

    /// The pack step with AVX2: packing, unpacking and RK4 compiled with AVX2 too.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    unsafe fn run_avx2(sims: &mut [Option<&mut Simulator>; WIDTH], n: usize) -> PackResults {
        let steps = PackSteps {
            rk4: step,
            rk4_split: split_step,
        };
        step_pack_with::<Avx4>(sims, n, steps)
    }

    /// [`run_avx2`] behind a safe signature, called by the kernel only after
    /// `avx2_detected()` (and checked again here).
    pub fn run(sims: &mut [Option<&mut Simulator>; WIDTH], n: usize) -> PackResults {
        assert!(avx2_detected(), "the AVX2 kernel needs an AVX2 CPU");
        // SAFETY: the CPU supports AVX2 (asserted above).
        unsafe { run_avx2(sims, n) }
    }

    /// [`step_avx2`] behind a safe signature, for [`crate::sim::step_pack_with`]. The kernel
    /// hands it out only after `avx2_detected()` (checked again here, once per call).
    pub fn step(
        model: &Physics<Avx4>,
        sea: &SeaPack<'_, Avx4>,
        t: Avx4,
        y: &Coordinates<Avx4>,
        h: Avx4,
        actuators: &Actuators<Avx4>,
    ) -> (Coordinates<Avx4>, AvxMask) {
        assert!(avx2_detected(), "the AVX2 kernel needs an AVX2 CPU");
        // SAFETY: the CPU supports AVX2 (asserted above).
        unsafe { step_avx2(model, sea, t, y, h, actuators) }
    }

    /// The tethered glider's physics step compiled with AVX2.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    unsafe fn tethered_step_avx2(
        ph: &tethered::physics::Physics,
        seas: &PackSeas<'_, Avx4>,
        t: Avx4,
        y: &tethered::Coordinates<Avx4>,
        h: Avx4,
        a: &tethered::Actuators<Avx4>,
    ) -> (tethered::Coordinates<Avx4>, AvxMask) {
        // Each lane's sea summed this step near its bodies, each stage shifted from it.
        let near = NearWaterPack::new(seas, ph, t, y);
        rk4_lanes(t, y, h, |t, y| {
            // SAFETY: this runs inside `tethered_step_avx2`, whose caller guarantees AVX2.
            unsafe { tethered_derivative(ph, &near, t, y, a) }
        })
    }

    /// The tethered glider's derivative compiled with AVX2.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    unsafe fn tethered_derivative(
        ph: &tethered::physics::Physics,
        near: &NearWaterPack<'_, Avx4>,
        t: Avx4,
        y: &tethered::Coordinates<Avx4>,
        a: &tethered::Actuators<Avx4>,
    ) -> (tethered::Coordinates<Avx4>, AvxMask) {
        let (dy, ok, _) = tethered::physics::derivative(ph, near, t, y, a);
        (dy, ok)
    }

    /// [`tethered_step_avx2`] behind a safe signature, for the tethered pack step. The
    /// kernel hands it out only after `avx2_detected()` (checked again here, once per call).
    pub fn tethered_step(
        ph: &tethered::physics::Physics,
        seas: &PackSeas<'_, Avx4>,
        t: Avx4,
        y: &tethered::Coordinates<Avx4>,
        h: Avx4,
        a: &tethered::Actuators<Avx4>,
    ) -> (tethered::Coordinates<Avx4>, AvxMask) {
        assert!(avx2_detected(), "the AVX2 kernel needs an AVX2 CPU");
        // SAFETY: the CPU supports AVX2 (asserted above).
        unsafe { tethered_step_avx2(ph, seas, t, y, h, a) }
    }

    /// The tethered glider's pack step with AVX2 (its per-lane sums, packing and unpacking
    /// compiled with AVX2 too).
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    unsafe fn run_tethered_avx2(
        sims: &mut [Option<&mut TetheredSimulator>; WIDTH],
        n: usize,
    ) -> PackResults {
        tethered::step_pack_with::<Avx4>(sims, n, tethered_step)
    }

    /// [`run_tethered_avx2`] behind a safe signature, called by the kernel only after
    /// `avx2_detected()` (and checked again here).
    pub fn run_tethered(
        sims: &mut [Option<&mut TetheredSimulator>; WIDTH],
        n: usize,
    ) -> PackResults {
        assert!(avx2_detected(), "the AVX2 kernel needs an AVX2 CPU");
        // SAFETY: the CPU supports AVX2 (asserted above).
        unsafe { run_tethered_avx2(sims, n) }
    }

    /// [`split_step_avx2`] behind a safe signature, like [`step`].
    pub fn split_step(
        model: &Physics<Avx4>,
        sea: &SeaPack<'_, Avx4>,
        t: Avx4,
        y: &Coordinates<Avx4>,
        h: Avx4,
        actuators: &Actuators<Avx4>,
    ) -> (Coordinates<Avx4>, AvxMask) {
        assert!(avx2_detected(), "the AVX2 kernel needs an AVX2 CPU");
        // SAFETY: the CPU supports AVX2 (asserted above).
        unsafe { split_step_avx2(model, sea, t, y, h, actuators) }
    }
}
