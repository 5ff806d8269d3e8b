//! Cooperative interrupts for long runs. A caller (the Python binding, to answer Ctrl-C)
//! installs a check on its thread with [`with_check`]; [`crate::Simulator::step`] calls it
//! every [`CHECK_EVERY_STEPS`] physics steps on that thread, counted across calls, and stops at
//! the last completed step when it returns true. Without a check installed a step costs one
//! thread-local decrement; nothing is allocated and the physics is untouched.

use std::cell::Cell;

/// Physics steps between two calls of the installed check (about 6 ms of simulation work).
pub const CHECK_EVERY_STEPS: u32 = 4096;

thread_local! {
    static CHECK: Cell<Option<fn() -> bool>> = const { Cell::new(None) };
    static COUNTDOWN: Cell<u32> = const { Cell::new(CHECK_EVERY_STEPS) };
}

/// Counts one physics step on this thread; every [`CHECK_EVERY_STEPS`]th call runs the
/// installed check and returns its answer (false without a check).
#[inline]
pub fn requested() -> bool {
    COUNTDOWN.with(|c| {
        let left = c.get().saturating_sub(1);
        if left > 0 {
            c.set(left);
            return false;
        }
        c.set(CHECK_EVERY_STEPS);
        CHECK.with(|f| f.get().is_some_and(|check| check()))
    })
}

/// Runs `f` with `check` installed on this thread (the previous check is restored after, also
/// on a panic).
pub fn with_check<T>(check: fn() -> bool, f: impl FnOnce() -> T) -> T {
    struct Restore(Option<fn() -> bool>);
    impl Drop for Restore {
        fn drop(&mut self) {
            CHECK.with(|c| c.set(self.0));
        }
    }
    let _restore = Restore(CHECK.with(|c| c.replace(Some(check))));
    f()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Config, DEFAULT_DT, SimError, Simulator};

    fn stop() -> bool {
        true
    }

    #[test]
    fn a_check_stops_a_long_step_at_a_completed_step_and_is_removed_after() {
        let mut sim = Simulator::new(Config::default(), DEFAULT_DT).unwrap();
        let err = with_check(stop, || sim.step(1_000_000)).unwrap_err();
        assert!(matches!(err, SimError::Interrupted { .. }), "{err}");
        let steps = (sim.state().time / DEFAULT_DT).round() as u32;
        assert!((1..=CHECK_EVERY_STEPS).contains(&steps), "{steps}");
        // A reference run without the check reaches the same state bitwise.
        let mut reference = Simulator::new(Config::default(), DEFAULT_DT).unwrap();
        reference.step(steps as usize).unwrap();
        assert_eq!(reference.state(), sim.state());
        // Without a check nothing stops; the simulator goes on from where it was.
        sim.step(2 * CHECK_EVERY_STEPS as usize).unwrap();
    }
}
