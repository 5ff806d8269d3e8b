//! The hot path allocates nothing: a physics step, an env step and a batch step (on one and
//! two threads, through episode ends and resets) make zero heap allocations, counted by a
//! global allocator.
//!
//! The counting allocator is the one place in the workspace that needs `unsafe`: a
//! `GlobalAlloc` cannot be written without it. Everything else stays `deny(unsafe_code)`.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use waveglider_env::EnvConfig;
use waveglider_env::batch::{AutoresetMode, Batch};
use waveglider_env::env::{Env, ResetOptions};
use waveglider_env::observation::OBS_DIM;
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

struct Counting;

/// Allocations on every thread. This binary holds this one test, so while it measures
/// nothing allocates but the code under test (its own threads included).
static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Heap allocations made, on any thread, while `f` runs.
fn allocations(f: impl FnOnce()) -> u64 {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    f();
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

#[test]
fn physics_env_and_batch_steps_do_not_allocate() {
    let mut sim = Simulator::new(Config::default(), DEFAULT_DT).unwrap();
    sim.step(10).unwrap();
    let count = allocations(|| sim.step(2_000).unwrap());
    assert_eq!(count, 0, "Simulator::step");

    let mut env = Env::new(Arc::new(EnvConfig::default())).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    env.reset(Some(3), &ResetOptions::default(), &mut obs)
        .unwrap();
    let action = [0.3f32, -0.2, 0.5];
    env.step(&action, &mut obs).unwrap();
    let count = allocations(|| {
        for _ in 0..20 {
            env.step(&action, &mut obs).unwrap();
        }
    });
    assert_eq!(count, 0, "Env::step");

    // The batch, workers included, on one and two threads; 3-step episodes, so the steps
    // measured cross episode ends (SAME_STEP resets inside the step).
    for threads in [1, 2] {
        let config = EnvConfig {
            max_episode_steps: 3,
            ..EnvConfig::default()
        };
        let mut batch = Batch::new(config, 4, threads, AutoresetMode::SameStep).unwrap();
        batch
            .reset(Some(1), &ResetOptions::default(), None)
            .unwrap();
        let actions = [0.1f32; 12];
        let mut buffer = vec![0.0f32; 4 * OBS_DIM];
        batch.step_into(&actions, &mut buffer).unwrap();
        let count = allocations(|| {
            for _ in 0..10 {
                batch.step_into(&actions, &mut buffer).unwrap();
            }
        });
        assert_eq!(count, 0, "Batch::step_into on {threads} thread(s)");
    }
}
