//! Fixed-step integration of the physics step, chosen by `integrator.method`
//! ([`IntegratorMethod`]):
//!
//! - [`rk4`]: classical RK4 over the whole vector field (the default; stable while
//!   dt · λ ≤ [`RK4_STABLE_PRODUCT`](crate::stability::RK4_STABLE_PRODUCT) for the stiffest
//!   mode, which is a wing on its stop);
//! - [`split`]: Strang splitting of the vector field into the stops' spring–damper (fast,
//!   substepped) and everything else (slow, one RK4 step): second order, stable while
//!   dt · λ ≤ the same product for the stiffest mode other than the stops'.
//!
//! Both are written once over the lane type ([`crate::simd::Lane`]); the choice is made once
//! per call of a simulator's step (one `match`, or one function pointer per pack step in the
//! lane kernel), never per stage.

pub mod rk4;
pub mod split;

pub use crate::params::IntegratorMethod;
