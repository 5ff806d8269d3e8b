//! The hot path's own trigonometric functions: [`sin_cos`] (wave phases and joint angles,
//! five pairs per derivative evaluation) and [`atan2`] (the two foils' angles of attack).
//!
//! Both are the classical fdlibm algorithms in plain Rust arithmetic, within 1 ulp of the
//! platform's functions (asserted in their tests). Why not the platform's: each call there is
//! a library call that saves and restores the floating-point environment, about 120–145
//! instructions against 45–60 here, and its bits depend on the C library and the CPU variant
//! it dispatches to; these are the same on every machine (no fused multiply–adds).
//!
//! These are the scalar forms and their constants; the lane type's forms (`crate::simd`) are
//! built from the same constants and have the same bits in every lane. (The spectral sea's
//! e^x is written once, for every lane type, there.)

pub(crate) mod atan2;
pub(crate) mod sin_cos;

pub use atan2::atan2;
pub use sin_cos::{BRANCHLESS_LIMIT, sin_cos};
