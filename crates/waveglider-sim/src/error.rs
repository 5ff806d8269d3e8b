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
    #[error("config field `{field}` must be in {}, got {}", readable(.range), number(*.value))]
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
    #[error("invalid config: {}", explain(.message))]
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
    #[error("`{name}` must be in {}, got {}", readable(.range), number(*.value))]
    OutOfRange {
        /// The argument's name.
        name: String,
        /// The value received.
        value: f64,
        /// The accepted range.
        range: String,
    },
    /// The integration produced a non-finite state or one outside the vehicle's physical
    /// envelope (the paper's: [`crate::state::envelope`]); the state was left as before the
    /// step.
    #[error(
        "the state diverged at t = {time} s: a step turned non-finite or left the physical \
         envelope ({envelope}); the simulator keeps the last physical state"
    )]
    Diverged {
        /// Simulation time of the last physical state (s).
        time: f64,
        /// What the vehicle's envelope bounds, and where its bounds are listed.
        envelope: &'static str,
    },
    /// The caller's interrupt check asked to stop; the state is the last completed step.
    #[error("interrupted at t = {time} s (the state is the last completed physics step)")]
    Interrupted {
        /// Simulation time of the last completed step (s).
        time: f64,
    },
}

/// A parser message with the allowed values spelled out where serde's words do not list them
/// (the wavenumber is a number or a rule name).
fn explain(message: &str) -> String {
    message.replace(
        "data did not match any variant of untagged enum Wavenumber",
        "expected a wavenumber in rad/m (a number) or \"dispersion\"",
    )
}

/// A number as people read it: plain when moderate, scientific notation (`1e6`, `2.5e-7`)
/// when large or tiny.
pub fn number(x: f64) -> String {
    let a = x.abs();
    if x.is_finite() && a != 0.0 && !(1e-4..1e5).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// `text` with every number in it written by [`number`] (ranges formatted elsewhere, such as
/// `[0, 1000000]`, become `[0, 1e6]`).
pub fn readable(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut token = String::new();
    let flush = |token: &mut String, out: &mut String| {
        match token.parse::<f64>() {
            Ok(x) if token.len() > 5 => out.push_str(&number(x)),
            _ => out.push_str(token),
        }
        token.clear();
    };
    for ch in text.chars() {
        let numeric = ch.is_ascii_digit() || ch == '.' || (ch == '-' && token.is_empty());
        if numeric {
            token.push(ch);
        } else {
            flush(&mut token, &mut out);
            out.push(ch);
        }
    }
    flush(&mut token, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_and_tiny_numbers_are_scientific() {
        assert_eq!(number(1e6), "1e6");
        assert_eq!(number(2.5e-7), "2.5e-7");
        assert_eq!(number(0.25), "0.25");
        assert_eq!(readable("[0, 1000000] kg"), "[0, 1e6] kg");
        assert_eq!(readable("[-1000000, 1e6]"), "[-1e6, 1e6]");
        let e = ConfigError::OutOfRange {
            field: "x".into(),
            value: 3e7,
            range: "[0, 10000000]".into(),
        };
        assert_eq!(
            e.to_string(),
            "config field `x` must be in [0, 1e7], got 3e7"
        );
    }
}
