//! The hot path's own trigonometric functions: [`sin_cos`] (wave phases and joint angles,
//! five pairs per derivative evaluation) and [`atan2`] (the two foils' angles of attack).
//!
//! Both are the classical fdlibm algorithms in plain Rust arithmetic, within 1 ulp of the
//! platform's functions (asserted in their tests). Why not the platform's: each call there is
//! a library call that saves and restores the floating-point environment, about 120–145
//! instructions against 45–60 here, and its bits depend on the C library and the CPU variant
//! it dispatches to; these are the same on every machine (no fused multiply–adds).

mod atan2;
mod exp;
pub mod lanes;
mod sin_cos;

pub use atan2::atan2;
pub use exp::exp_neg;
pub use sin_cos::{BRANCHLESS_LIMIT, sin_cos};
