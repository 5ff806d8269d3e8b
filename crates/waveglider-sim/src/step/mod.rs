//! The physics step, written once over the lane type: `f64` for one simulator
//! ([`Simulator::step`](crate::sim::Simulator::step)), a four-lane type for a pack of them
//! (the lane kernel, which compiles it once per instruction set). Each physics step slews the
//! stops and the rudder toward their commands, integrates the coordinates over the step with the actuators held ([`stage`]),
//! scales the attitude back to a unit quaternion ([`coords`]) and accepts or refuses the
//! result ([`accept`]); a refused lane keeps its last accepted state and stops.

pub(crate) mod accept;
pub(crate) mod coords;
pub(crate) mod stage;

use crate::error::SimError;
use crate::simd::{Lane, Lane4, Select, WIDTH};
use crate::state::State;
use accept::{StepBounds, accepted};
use coords::{COUNT, Coordinates, with_unit_attitude};
use stage::Actuators;

/// What one physics step carries to the next: the integrated coordinates, the time, and the
/// stop angles and rudder deflection as they were held through the step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Carried<T: Lane = f64> {
    /// The integrated coordinates.
    pub(crate) y: Coordinates<T>,
    /// t (s).
    pub(crate) time: T,
    /// The stop angles (rad).
    pub(crate) limits: [T; 2],
    /// The rudder deflection (rad).
    pub(crate) rudder: T,
}

crate::simd::pack_fields!(Carried {
    y,
    time,
    limits,
    rudder
});

impl Carried {
    /// What `s` carries.
    pub(crate) fn of(s: &State) -> Self {
        Carried {
            y: coords::of_state(s),
            time: s.time,
            limits: s.limits,
            rudder: s.rudder,
        }
    }

    /// The state it is.
    pub(crate) fn state(&self) -> State {
        coords::to_state(&self.y, self.time, self.limits, self.rudder)
    }
}

impl<L: Lane4> Carried<L> {
    /// Each lane's.
    #[inline(always)]
    pub(crate) fn lanes(&self) -> [Carried; WIDTH] {
        let columns: [[f64; WIDTH]; COUNT] = std::array::from_fn(|i| self.y[i].to_array());
        let (time, rudder) = (self.time.to_array(), self.rudder.to_array());
        let limits = self.limits.map(|h| h.to_array());
        std::array::from_fn(|l| Carried {
            y: Coordinates::from_fn(|i, _| columns[i][l]),
            time: time[l],
            limits: [limits[0][l], limits[1][l]],
            rudder: rudder[l],
        })
    }
}

impl<T: Lane> Select<T> for Carried<T> {
    #[inline(always)]
    fn select(mask: T::Mask, a: Self, b: Self) -> Self {
        Carried {
            y: Select::select(mask, a.y, b.y),
            time: T::select(mask, a.time, b.time),
            limits: [
                T::select(mask, a.limits[0], b.limits[0]),
                T::select(mask, a.limits[1], b.limits[1]),
            ],
            rudder: T::select(mask, a.rudder, b.rudder),
        }
    }
}

/// What holds through a call's physics steps, per simulator: the physics step, the commands,
/// how far a stop and the rudder may move in one step, and the acceptance bounds.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Controls<T: Lane = f64> {
    /// The physics step (s).
    pub(crate) dt: T,
    /// The stop angle commands (rad).
    pub(crate) limits: [T; 2],
    /// The thrust command (N).
    pub(crate) thrust: T,
    /// The rudder command (rad).
    pub(crate) rudder: T,
    /// The stops' largest move in one step (rad).
    pub(crate) stop_move: T,
    /// The rudder's largest move in one step (rad).
    pub(crate) rudder_move: T,
    /// `rk4-split`: the RK4 substeps of each half step of the stop flow (1 for RK4).
    pub(crate) stop_substeps: T,
    /// What an accepted step may do.
    pub(crate) bounds: StepBounds<T>,
}

crate::simd::pack_fields!(Controls {
    dt,
    limits,
    thrust,
    rudder,
    stop_move,
    rudder_move,
    stop_substeps,
    bounds
});

/// `current` moved toward `command` by at most `max_move`.
#[inline(always)]
fn toward<T: Lane>(current: T, command: T, max_move: T) -> T {
    current + (command - current).clamp(-max_move, max_move)
}

/// One physics step from `x` under `c`: the stops and the rudder slewed toward their
/// commands and held, `integrate(t, y, dt, actuators)` over the step (the coordinates after
/// it and where it is valid), the attitude normalised. Returns the next carried state and
/// where it is accepted.
#[inline(always)]
pub(crate) fn step<T: Lane>(
    x: &Carried<T>,
    c: &Controls<T>,
    integrate: impl FnOnce(T, &Coordinates<T>, T, &Actuators<T>) -> (Coordinates<T>, T::Mask),
) -> (Carried<T>, T::Mask) {
    let limits = [
        toward(x.limits[0], c.limits[0], c.stop_move),
        toward(x.limits[1], c.limits[1], c.stop_move),
    ];
    // The rudder moves like a stop: toward its command at a limited rate, held at its
    // end-of-step value through the step.
    let rudder = toward(x.rudder, c.rudder, c.rudder_move);
    let actuators = Actuators {
        limits,
        thrust_cmd: c.thrust,
        rudder,
        rudder_rate: (rudder - x.rudder) / c.dt,
        stop_substeps: c.stop_substeps,
    };
    let (y1, ok) = integrate(x.time, &x.y, c.dt, &actuators);
    let next = Carried {
        y: with_unit_attitude(&y1),
        time: x.time + c.dt,
        limits,
        rudder,
    };
    let accept = ok & accepted(&x.y, &next, &c.bounds);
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
    /// The error for a lane that stopped at `time`.
    pub(crate) fn error(self, time: f64) -> SimError {
        match self {
            Stop::Diverged => SimError::Diverged { time },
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
pub(crate) fn run<T: Lane>(
    x: &mut Carried<T>,
    mut live: T::Mask,
    c: &Controls<T>,
    n: usize,
    mut integrate: impl FnMut(T, &Coordinates<T>, T, &Actuators<T>) -> (Coordinates<T>, T::Mask),
    mut stopped: impl FnMut(T::Mask, T, Stop),
) {
    for _ in 0..n {
        if crate::interrupt::requested() {
            stopped(live, x.time, Stop::Interrupted);
            return;
        }
        let (next, ok) = step(x, c, &mut integrate);
        let accept = live & ok;
        let refused = live & !accept;
        if T::any(refused) {
            stopped(refused, x.time, Stop::Diverged);
        }
        live = accept;
        *x = Select::select(accept, next, *x);
        if !T::any(live) {
            return;
        }
    }
}
