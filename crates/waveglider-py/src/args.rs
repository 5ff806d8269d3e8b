//! Arguments and long calls: integer arguments checked with their name (a negative or
//! non-integer count is an `InvalidInputError`, not an `OverflowError` or a silent
//! truncation), objects borrowed with a clear error when another thread is using them, and
//! long calls that answer Ctrl-C.

use std::cell::{Cell, RefCell};
use std::time::{Duration, Instant};

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyBool;
use waveglider_sim::SimError;

use crate::config::type_name;
use crate::errors::{Class, catch, error, invalid_input, sim_error};

/// An integer argument in [lo, hi]: a Python `int` or anything with `__index__` (numpy
/// integers); booleans, floats and strings are refused, naming the argument.
pub fn integer(name: &str, obj: &Bound<'_, PyAny>, lo: u64, hi: u64) -> PyResult<u64> {
    let refuse = || {
        let got = obj.repr().map(|r| r.to_string()).unwrap_or_default();
        let kind = type_name(obj);
        let hi = match hi {
            u64::MAX => "2^64 − 1".to_string(),
            h if h >= 1_000_000_000 => waveglider_sim::error::number(h as f64),
            h => h.to_string(),
        };
        invalid_input(format!(
            "{name} must be an integer in [{lo}, {hi}], got {got} ({kind})"
        ))
    };
    if obj.is_instance_of::<PyBool>() || !obj.hasattr("__index__").unwrap_or(false) {
        return Err(refuse());
    }
    let value: i128 = obj
        .call_method0("__index__")
        .and_then(|i| i.extract())
        .map_err(|_| refuse())?;
    if value < i128::from(lo) || value > i128::from(hi) {
        return Err(refuse());
    }
    Ok(value as u64)
}

/// [`integer`] for an optional argument (`None` stays `None`).
pub fn optional_integer(
    name: &str,
    obj: Option<&Bound<'_, PyAny>>,
    lo: u64,
    hi: u64,
) -> PyResult<Option<u64>> {
    match obj {
        Some(o) if !o.is_none() => integer(name, o, lo, hi).map(Some),
        _ => Ok(None),
    }
}

/// The error for an object another thread is using.
pub fn busy(what: &str) -> PyErr {
    error(
        Class::ConcurrentUse,
        format!(
            "this {what} is in use by another thread (a call on it is running); use one {what} \
             per thread"
        ),
    )
}

/// Wall time between two looks at the interpreter's pending signals during a long call.
const SIGNAL_CHECK_PERIOD: Duration = Duration::from_millis(50);

thread_local! {
    static PENDING: RefCell<Option<PyErr>> = const { RefCell::new(None) };
    static LAST_CHECK: Cell<Option<Instant>> = const { Cell::new(None) };
}

/// Runs the interpreter's signal handlers now (the GIL is taken for it); true when one
/// raised (Ctrl-C: `KeyboardInterrupt`), which is kept for [`take_pending`].
pub fn signalled() -> bool {
    Python::attach(|py| match py.check_signals() {
        Ok(()) => false,
        Err(e) => {
            PENDING.with(|p| *p.borrow_mut() = Some(e));
            true
        }
    })
}

/// [`signalled`], at most every [`SIGNAL_CHECK_PERIOD`] (the simulator's interrupt check).
fn signalled_now_and_then() -> bool {
    let now = Instant::now();
    let due = LAST_CHECK.with(|last| match last.get() {
        Some(t) if now.duration_since(t) < SIGNAL_CHECK_PERIOD => false,
        _ => {
            last.set(Some(now));
            true
        }
    });
    due && signalled()
}

/// The exception a signal handler raised during the last interrupted call.
pub fn take_pending() -> PyErr {
    PENDING
        .with(|p| p.borrow_mut().take())
        .unwrap_or_else(|| PyKeyboardInterrupt::new_err("interrupted"))
}

/// Runs a simulation call with the GIL released, answering signals: every few thousand
/// physics steps (at most every 50 ms) the interpreter's handlers run; when one raises
/// (Ctrl-C), the simulator stops at its last completed physics step and that exception is
/// returned.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, SimError> + Send,
) -> PyResult<T> {
    let result =
        py.detach(|| catch(|| waveglider_sim::interrupt::with_check(signalled_now_and_then, f)))?;
    match result {
        Ok(v) => Ok(v),
        Err(SimError::Interrupted { .. }) => Err(take_pending()),
        Err(e) => Err(sim_error(e)),
    }
}

/// A real-number argument (a Python `float` or `int`, a numpy number; not a bool), or an
/// `InvalidInputError` naming it. Non-finite values pass: the callee checks the range and
/// names the argument again.
pub fn real(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    let refuse = || {
        let got = obj.repr().map(|r| r.to_string()).unwrap_or_default();
        let kind = type_name(obj);
        invalid_input(format!("{name} must be a real number, got {got} ({kind})"))
    };
    if obj.is_instance_of::<PyBool>() {
        return Err(refuse());
    }
    obj.extract::<f64>().map_err(|_| refuse())
}

/// `N` real numbers (a tuple, list or array of exactly `N`), or an `InvalidInputError`
/// naming the argument and the entry.
pub fn reals<const N: usize>(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; N]> {
    let refuse = |what: String| {
        let got = obj.repr().map(|r| r.to_string()).unwrap_or_default();
        invalid_input(format!("{name} must be {what}, got {got}"))
    };
    if obj.is_instance_of::<pyo3::types::PyString>() {
        return Err(refuse(format!("a sequence of {N} real numbers")));
    }
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .and_then(|it| it.collect::<PyResult<Vec<_>>>())
        .map_err(|_| refuse(format!("a sequence of {N} real numbers")))?;
    if items.len() != N {
        return Err(refuse(format!(
            "a sequence of {N} real numbers (it has {})",
            items.len()
        )));
    }
    let mut out = [0.0; N];
    for (i, (slot, item)) in out.iter_mut().zip(&items).enumerate() {
        *slot = real(&format!("{name}[{i}]"), item)?;
    }
    Ok(out)
}

/// Named extractors for `#[pyo3(from_py_with = ...)]`: an argument of the wrong type is an
/// `InvalidInputError` that names it (Python's own `TypeError` leaves the name to a note).
macro_rules! named_arguments {
    ($($fn:ident: $name:literal => real;)* $(@$afn:ident: $aname:literal => [$n:literal];)* $(?$ofn:ident: $oname:literal => [$on:literal];)*) => {
        $(pub fn $fn(obj: &Bound<'_, PyAny>) -> PyResult<f64> { real($name, obj) })*
        $(pub fn $afn(obj: &Bound<'_, PyAny>) -> PyResult<[f64; $n]> { reals($aname, obj) })*
        $(pub fn $ofn(obj: &Bound<'_, PyAny>) -> PyResult<Option<[f64; $on]>> {
            if obj.is_none() { Ok(None) } else { reals($oname, obj).map(Some) }
        })*
    };
}

named_arguments! {
    dt: "dt" => real;
    time: "time" => real;
    thrust: "thrust" => real;
    duration: "duration" => real;
    sample_every: "sample_every" => real;
    surface_z: "surface_z" => real;
    @position: "position" => [3];
    @rpy: "rpy" => [3];
    @joints: "joints" => [2];
    ?velocity: "velocity" => [8];
    ?limits: "limits" => [2];
}

/// An optional real argument named `rudder` (None keeps the current command).
pub fn rudder(obj: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
    if obj.is_none() {
        Ok(None)
    } else {
        real("rudder", obj).map(Some)
    }
}

/// Runs `f` (GIL released by the caller) with the signal check installed, and returns its
/// result with the exception a signal handler raised meanwhile, if any: the caller undoes
/// the interrupted work and raises it.
pub fn watching_signals<T>(f: impl FnOnce() -> T) -> (T, Option<PyErr>) {
    PENDING.with(|p| p.borrow_mut().take());
    let value = waveglider_sim::interrupt::with_check(signalled_now_and_then, f);
    (value, PENDING.with(|p| p.borrow_mut().take()))
}
