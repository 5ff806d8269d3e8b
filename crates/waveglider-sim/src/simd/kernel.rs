//! The lane kernel: [`step_pack`] steps up to four simulators at once, one env per lane of
//! [`F64x4`](super::F64x4), with the derivative compiled for the best instruction set this
//! CPU has, picked once at run time:
//!
//! - [`Isa::Avx2`]: the same generic code compiled with AVX2 enabled, so that each
//!   four-lane operation is one 256-bit instruction (x86-64 CPUs since 2013);
//! - [`Isa::Portable`]: compiled for the build's baseline target (on x86-64, SSE2: two lanes
//!   per instruction); used everywhere else.
//!
//! Both are bitwise the scalar path in every lane (module [`super`] says why; FMA is not
//! enabled, so no multiply–add is fused). `WAVEGLIDER_ISA=portable` in the environment forces
//! the portable build (for comparison runs).
//!
//! # Safety
//!
//! This is the crate's only module with `unsafe`. Its one invariant: the AVX2 builds of the
//! step and derivative ([`avx2_step`], [`avx2_derivative`]) is called only after `is_x86_feature_detected!("avx2")` returned
//! true in this process, because it may execute AVX2 instructions. [`stage_for`] is the only
//! place that hands it out, and it checks first.
#![allow(unsafe_code)]

use crate::model::Physics;
use crate::sea::SeaPack;
pub use crate::sim::PackResults;
use crate::sim::{Actuators, PackStep, Simulator, derivative_pack, rk4_pack, step_pack_with};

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
    Some(step_pack_with(sims, n, stage_for(isa)?))
}

/// The physics step compiled for `isa`, if this CPU can run it.
fn stage_for(isa: Isa) -> Option<PackStep> {
    match isa {
        Isa::Portable => Some(portable_step),
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 if avx2_detected() => Some(avx2_checked),
        Isa::Avx2 => None,
    }
}

type Coordinates = nalgebra::SVector<F64x4, 20>;

/// The baseline build of the derivative.
#[inline(never)]
fn portable_derivative(
    model: &Physics<F64x4>,
    sea: &SeaPack<'_>,
    t: F64x4,
    y: &Coordinates,
    actuators: &Actuators<F64x4>,
) -> (Coordinates, Mask4) {
    derivative_pack(model, sea, t, y, actuators)
}

/// The baseline build of the physics step.
fn portable_step(
    model: &Physics<F64x4>,
    sea: &SeaPack<'_>,
    t: F64x4,
    y: &Coordinates,
    h: F64x4,
    actuators: &Actuators<F64x4>,
) -> (Coordinates, Mask4) {
    rk4_pack(t, y, h, |t, y| {
        portable_derivative(model, sea, t, y, actuators)
    })
}

/// The AVX2 build of the derivative: everything [`derivative_pack`] inlines is compiled
/// with AVX2.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
unsafe fn avx2_derivative(
    model: &Physics<F64x4>,
    sea: &SeaPack<'_>,
    t: F64x4,
    y: &Coordinates,
    actuators: &Actuators<F64x4>,
) -> (Coordinates, Mask4) {
    derivative_pack(model, sea, t, y, actuators)
}

/// The AVX2 build of the physics step (RK4 around [`avx2_derivative`]).
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
unsafe fn avx2_step(
    model: &Physics<F64x4>,
    sea: &SeaPack<'_>,
    t: F64x4,
    y: &Coordinates,
    h: F64x4,
    actuators: &Actuators<F64x4>,
) -> (Coordinates, Mask4) {
    rk4_pack(t, y, h, |t, y| {
        // SAFETY: this runs inside `avx2_step`, whose caller guarantees AVX2.
        unsafe { avx2_derivative(model, sea, t, y, actuators) }
    })
}

/// [`avx2_step`] behind a safe signature; handed out only by [`stage_for`] after the check.
#[cfg(target_arch = "x86_64")]
fn avx2_checked(
    model: &Physics<F64x4>,
    sea: &SeaPack<'_>,
    t: F64x4,
    y: &Coordinates,
    h: F64x4,
    actuators: &Actuators<F64x4>,
) -> (Coordinates, Mask4) {
    // SAFETY: `stage_for` returns this function only when `avx2_detected()` is true.
    unsafe { avx2_step(model, sea, t, y, h, actuators) }
}
