//! The tethered glider's lane kernel: up to four gliders stepped at once, one per lane, by
//! the same step, RK4 and derivative as one glider ([`crate::step::run`],
//! [`crate::integrator::rk4::rk4_lanes`], [`physics::derivative`] over the lane type). Each
//! physics step sums every lane's sea near its own bodies ([`NearWaterPack`]: the three sums
//! of one glider, lane by lane) and each RK4 stage's water is shifted from them in lanes.
//! Every lane's result and final state are bitwise those of its own
//! [`TetheredSimulator::step`]. The sums run across the gliders' components when every one
//! of the four seas is spectral, else lane by lane. A pack whose gliders cannot share it
//! (different parameters or physics steps, or any of them reading the water at every point)
//! is stepped one glider after another.
//!
//! [`crate::simd::kernel`] compiles [`step_pack_with`] once per instruction set.

use super::water::PackSeas;
use super::{Carried, Controls, Tethered, TetheredSimulator, WaterSampling, envelope, physics};
use crate::sim::LANE_TABLE;
use crate::sim::PackResults;
use crate::simd::{Lane, Lane4, Pack, WIDTH, lane_of};
use crate::step;

use physics::{Actuators, Coordinates, Physics};

/// One physics step of a pack (each lane's sea summed near its bodies, RK4 over the
/// derivative in that water), as one instruction set's build compiles it.
pub(crate) type PackStep<L> = fn(
    &Physics,
    &PackSeas<'_, L>,
    L,
    &Coordinates<L>,
    L,
    &Actuators<L>,
) -> (Coordinates<L>, <L as Lane>::Mask);

impl TetheredSimulator {
    /// Whether `other` can share a pack with this glider: the same physics (parameters and
    /// reading of the water, which the lane kernel needs to be `"local"`) and physics step.
    pub fn packable_with(&self, other: &TetheredSimulator) -> bool {
        self.physics.water == WaterSampling::Local
            && other.physics.water == WaterSampling::Local
            && self.physics.params.same_bits(&other.physics.params)
            && self.dt.to_bits() == other.dt.to_bits()
    }
}

/// Lane `l` of a packed carried state.
#[inline(always)]
fn lane<L: Lane4>(x: &Carried<L>, l: usize) -> Carried {
    Carried {
        y: lane_of(&x.y, l),
        time: x.time.to_array()[l],
        limits: [x.limits[0].to_array()[l], x.limits[1].to_array()[l]],
        rudder: x.rudder.to_array()[l],
    }
}

/// [`TetheredSimulator::step`]`(n)` for up to [`WIDTH`] gliders at once, in lanes, with
/// `rk4` the physics step of one instruction set's build: each lane's result and final
/// state are bitwise its own `step(n)`; a lane that diverges keeps its last accepted state
/// and stops while the others go on.
#[inline(always)]
pub(crate) fn step_pack_with<L: Lane4>(
    sims: &mut [Option<&mut TetheredSimulator>; WIDTH],
    n: usize,
    rk4: PackStep<L>,
) -> PackResults {
    let Some(first) = sims.iter().position(Option::is_some) else {
        return [const { None }; WIDTH];
    };
    let active: [bool; WIDTH] = std::array::from_fn(|l| sims[l].is_some());
    let packable = {
        let lead = sims[first].as_deref().expect("the first active lane");
        sims.iter().flatten().all(|s| lead.packable_with(s))
    };
    if !packable || active.iter().filter(|a| **a).count() < 2 {
        return std::array::from_fn(|l| sims[l].as_deref_mut().map(|s| s.step(n)));
    }
    let mut results: PackResults = std::array::from_fn(|l| active[l].then_some(Ok(())));
    // The pack's interleaved sea components, in this thread's table (the paper vehicle's
    // kernel's): filled here, read by every physics step of the call, moved out and back so
    // that it keeps its memory.
    let mut table = LANE_TABLE.take();
    let table = &mut table;
    let lanes: [Carried; WIDTH] = {
        let lead: &TetheredSimulator = sims[first].as_deref().expect("the first active lane");
        // Empty lanes compute a copy of the first glider; their results are dropped.
        let refs: [&TetheredSimulator; WIDTH] =
            std::array::from_fn(|l| sims[l].as_deref().unwrap_or(lead));
        let physics = &lead.physics;
        let seas = PackSeas::new(
            refs.map(|s| &s.sea),
            table.fill_spectral(refs.map(|s| &s.sea)),
        );
        let controls = refs.map(|s| s.controls());
        let controls: Controls<L> = Pack::pack(controls.each_ref());
        let states = refs.map(|s| s.state);
        let mut x: Carried<L> = Pack::pack(states.each_ref());
        step::run::<Tethered, L>(
            &mut x,
            L::mask_from_array(active),
            &controls,
            n,
            |t, y, h, a| rk4(physics, &seas, t, y, h, a),
            |stopped, time, why| {
                let (stopped, time) = (L::mask_to_array(stopped), time.to_array());
                for l in 0..WIDTH {
                    if stopped[l] {
                        results[l] = Some(Err(why.error(time[l], envelope::WHAT)));
                    }
                }
            },
        );
        std::array::from_fn(|l| lane(&x, l))
    };
    LANE_TABLE.set(std::mem::take(table));
    for (sim, x) in sims.iter_mut().zip(lanes) {
        if let Some(sim) = sim {
            sim.state = x;
        }
    }
    results
}
