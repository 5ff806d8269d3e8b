//! The incremental sea allocates nothing per step: its trackers are sized when the sea is set
//! and the lane kernel's interleaved copy grows once per thread.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use waveglider_sim::params::{SeaKind, Spreading, Summation};
use waveglider_sim::simd::kernel;
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

struct Counting;

thread_local! {
    static HERE: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = HERE.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = HERE.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations_here(f: impl FnOnce()) -> u64 {
    let before = HERE.with(Cell::get);
    f();
    HERE.with(Cell::get) - before
}

#[test]
fn incremental_steps_scalar_and_packed_do_not_allocate() {
    let sims: Vec<Simulator> = (0..4)
        .map(|seed| {
            let mut c = Config::default();
            c.sea.kind = SeaKind::Jonswap;
            c.sea.spreading_s = Spreading::CosTwoS(10.0);
            c.sea.seed = seed;
            c.sea.summation = Summation::Incremental;
            Simulator::new(c, DEFAULT_DT).unwrap()
        })
        .collect();
    let mut one = sims[0].clone();
    one.step(10).unwrap();
    assert_eq!(allocations_here(|| one.step(1_000).unwrap()), 0, "step");
    let mut packed = sims.clone();
    let mut step = |n| {
        let mut it = packed.iter_mut();
        let mut refs: [Option<&mut Simulator>; 4] = std::array::from_fn(|_| it.next());
        kernel::step_pack(&mut refs, n);
    };
    step(10);
    assert_eq!(allocations_here(|| step(1_000)), 0, "step_pack");
    // A reset and a new sea of as many components: still nothing.
    let state = *one.state();
    let sea = one.config().sea;
    let current = one.config().current;
    let count = allocations_here(|| {
        one.reset(state).unwrap();
        one.set_sea(sea, current).unwrap();
        one.step(100).unwrap();
    });
    assert_eq!(count, 0, "reset, set_sea and step");
}
