//! The physics step, written once over the vehicle ([`Vehicle`]) and the lane type: `f64`
//! for one simulator ([`Simulator::step`](crate::sim::Simulator::step)), a four-lane type for
//! a pack of them (the lane kernel, which compiles it once per instruction set). Each physics
//! step moves the vehicle's actuators toward their commands and holds them
//! ([`Vehicle::actuate`]), integrates the coordinates over the step ([`crate::vehicle::rk4`]
//! or the vehicle's own integrator), carries the result on ([`Vehicle::advance`]) and accepts
//! or refuses it ([`Vehicle::accepted`]); a refused lane keeps its last accepted state and
//! stops.

use crate::error::SimError;
use crate::simd::{Lane, Select};
use crate::vehicle::Vehicle;

/// One physics step of vehicle `V` from `x` under `c`: its actuators moved and held,
/// `integrate(t, y, dt, actuators)` over the step (the coordinates after it and where it is
/// valid), the result carried on. Returns the next carried state and where it is accepted.
#[inline(always)]
pub(crate) fn step<V: Vehicle<T>, T: Lane>(
    x: &V::Carried,
    c: &V::Controls,
    integrate: impl FnOnce(T, &V::Coordinates, T, &V::Actuators) -> (V::Coordinates, T::Mask),
) -> (V::Carried, T::Mask) {
    let actuators = V::actuate(x, c);
    let (y1, ok) = integrate(V::time(x), V::coordinates(x), V::dt(c), &actuators);
    let next = V::advance(x, c, &actuators, &y1);
    let accept = ok & V::accepted(x, &next, c);
    (next, accept)
}

/// Why a lane stopped before its last step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stop {
    /// Its step was refused ([`SimError::Diverged`]).
    Diverged,
    /// The thread's interrupt check asked to stop ([`SimError::Interrupted`]).
    Interrupted,
}

impl Stop {
    /// The error for a lane of a vehicle with the physical `envelope` (what it bounds) that
    /// stopped at `time`.
    pub(crate) fn error(self, time: f64, envelope: &'static str) -> SimError {
        match self {
            Stop::Diverged => SimError::Diverged { time, envelope },
            Stop::Interrupted => SimError::Interrupted { time },
        }
    }
}

/// Up to `n` physics steps of the lanes set in `live`, from `x`: each lane goes on until its
/// step is refused, and all stop when the thread's interrupt check asks to
/// ([`crate::interrupt::requested`], once per step). `stopped(lanes, time, why)` hears of the
/// lanes that stop early, with the time of their last accepted state, which `x` keeps for
/// them.
#[inline(always)]
pub(crate) fn run<V: Vehicle<T>, T: Lane>(
    x: &mut V::Carried,
    mut live: T::Mask,
    c: &V::Controls,
    n: usize,
    mut integrate: impl FnMut(T, &V::Coordinates, T, &V::Actuators) -> (V::Coordinates, T::Mask),
    mut stopped: impl FnMut(T::Mask, T, Stop),
) {
    for _ in 0..n {
        if crate::interrupt::requested() {
            stopped(live, V::time(x), Stop::Interrupted);
            return;
        }
        let (next, ok) = step::<V, T>(x, c, &mut integrate);
        let accept = live & ok;
        let refused = live & !accept;
        if T::any(refused) {
            stopped(refused, V::time(x), Stop::Diverged);
        }
        live = accept;
        *x = Select::select(accept, next, *x);
        if !T::any(live) {
            return;
        }
    }
}
