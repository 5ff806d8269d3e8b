//! Rigid multibody dynamics of the hull → wing₁, hull → wing₂ tree. One algorithm per file:
//! [`rnea`] (inverse dynamics), [`mass_matrix`] (composite-rigid-body and Algorithm 1),
//! [`forward`] (accelerations, fast path and the paper's reference path), [`ldlt`] (the 5×5
//! symmetric solve of the fast path).

pub mod forward;
pub mod ldlt;
pub mod mass_matrix;
pub mod rnea;
