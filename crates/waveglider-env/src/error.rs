//! The task's typed errors.

use thiserror::Error;
use waveglider_sim::ConfigError;

/// An environment that cannot be built or an input it cannot take.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EnvError {
    /// The vehicle or environment configuration is invalid (names the field).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// An action of the wrong length.
    #[error("expected an action of shape ({expected},), got ({got},)")]
    ActionShape {
        /// Expected length.
        expected: usize,
        /// Received length.
        got: usize,
    },
    /// A NaN or infinite action entry.
    #[error("action[{index}] must be finite, got {value}")]
    NonFiniteAction {
        /// Index of the entry (flat index within the batch for batched steps).
        index: usize,
        /// The value.
        value: f32,
    },
    /// A reset option outside its range.
    #[error("reset option `{name}` must be in {range}, got {value}")]
    ResetOption {
        /// Option name.
        name: &'static str,
        /// The value.
        value: f64,
        /// The accepted range.
        range: String,
    },
    /// `step` before the first `reset`.
    #[error("the environment must be reset before it is stepped")]
    NotReset,
    /// A saved environment state that does not fit this environment.
    #[error("invalid environment state: {0}")]
    InvalidState(String),
}
