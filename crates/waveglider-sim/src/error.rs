//! The simulator's typed errors.

use thiserror::Error;

/// A configuration that cannot be used. Every variant names the offending field by its dotted
/// path (`wing.chord_m`).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// A key that no parameter has.
    #[error("unknown config field `{field}` (known here: {known})")]
    UnknownField {
        /// Dotted path of the key.
        field: String,
        /// The keys that exist at that level.
        known: String,
    },
    /// A value of the wrong kind.
    #[error("config field `{field}`: expected {expected}, got {got}")]
    InvalidType {
        /// Dotted path of the key.
        field: String,
        /// What was expected.
        expected: String,
        /// What was received.
        got: String,
    },
    /// A NaN or an infinity.
    #[error("config field `{field}` must be finite, got {value}")]
    NotFinite {
        /// Dotted path of the key.
        field: String,
        /// The value received.
        value: f64,
    },
    /// A finite value outside its documented range.
    #[error("config field `{field}` must be in {range}, got {value}")]
    OutOfRange {
        /// Dotted path of the key.
        field: String,
        /// The value received.
        value: f64,
        /// The accepted range.
        range: String,
    },
    /// A preset name that does not exist.
    #[error("unknown preset `{name}` (known: {known})")]
    UnknownPreset {
        /// The name received.
        name: String,
        /// The known names.
        known: String,
    },
    /// TOML that does not parse, or a field serde rejects (the message names the field).
    #[error("invalid config: {message}")]
    Parse {
        /// The parser's message.
        message: String,
    },
}

/// A simulation input that cannot be used (a state or a command).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A non-finite input value.
    #[error("`{name}` must be finite, got {value}")]
    NotFinite {
        /// The argument's name.
        name: String,
        /// The value received.
        value: f64,
    },
    /// A finite input out of its range.
    #[error("`{name}` must be in {range}, got {value}")]
    OutOfRange {
        /// The argument's name.
        name: String,
        /// The value received.
        value: f64,
        /// The accepted range.
        range: String,
    },
    /// The integration produced a non-finite state; the state was left as before the step.
    #[error("the state diverged (non-finite) at t = {time} s")]
    Diverged {
        /// Simulation time of the last finite state (s).
        time: f64,
    },
}
