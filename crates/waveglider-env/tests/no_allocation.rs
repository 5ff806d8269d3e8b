//! The hot path allocates nothing in the project's code, and the thread pool's queue only
//! amortised blocks, counted by a global allocator on every thread:
//! - `Simulator::step` and `Env::step` (through episode ends and their resets), and the
//!   tethered glider's step, pack step and envs, run on the test's own thread and make
//!   exactly zero allocations: that is deterministic;
//! - a batch step hands its work to rayon, whose job queues are linked blocks that grow as
//!   jobs are pushed (about one small block per 63 jobs injected into the pool) and whose
//!   work-stealing depends on scheduling. What is asserted there cannot fail from scheduling
//!   alone: over 400 batch steps on one and on two threads, at most one allocation per 16
//!   steps on average (the counts measured are printed; they are a few per 400 steps), which
//!   a single allocation per step, anywhere in the per-env work, would break at once.
//!
//! The counting allocator is the one place in the workspace that needs `unsafe`: a
//! `GlobalAlloc` cannot be written without it. Everything else stays `deny(unsafe_code)`.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use waveglider_env::EnvConfig;
use waveglider_env::batch::{AutoresetMode, Batch};
use waveglider_env::env::{Env, ResetOptions};
use waveglider_env::observation::OBS_DIM;
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

struct Counting;

/// Allocations on every thread (the batch's workers included).
static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    /// Allocations on this thread alone: what the single-threaded parts are held to, so that
    /// the test harness's own threads cannot disturb them.
    static HERE: Cell<u64> = const { Cell::new(0) };
}

fn count_one() {
    ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    // `try_with`: a thread being torn down has no thread-locals left; its allocations count
    // globally only.
    let _ = HERE.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Heap allocations made on this thread while `f` runs.
fn allocations_here(f: impl FnOnce()) -> u64 {
    let before = HERE.with(Cell::get);
    f();
    HERE.with(Cell::get) - before
}

/// Heap allocations made on any thread while `f` runs.
fn allocations(f: impl FnOnce()) -> u64 {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    f();
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

/// Allocations on this thread over 12 steps of `env` through its 4-step episodes' resets
/// (after a first reset and step, which size what they reuse).
fn step_and_reset_allocations<B: waveglider_env::tasks::Registered>(env: &mut Env<B>) -> u64 {
    let mut obs = [0.0f32; 32];
    let n = env.obs_dim();
    env.reset(Some(3), &ResetOptions::default(), &mut obs[..n])
        .unwrap();
    let action = vec![0.2f32; env.action_dim()];
    env.step(&action, &mut obs[..n]).unwrap();
    allocations_here(|| {
        for _ in 0..12 {
            let info = env.step(&action, &mut obs[..n]).unwrap();
            if info.terminated || info.truncated {
                env.reset(None, &ResetOptions::default(), &mut obs[..n])
                    .unwrap();
            }
        }
    })
}

#[test]
fn physics_env_and_batch_steps_do_not_allocate() {
    let mut sim = Simulator::new(Config::default(), DEFAULT_DT).unwrap();
    sim.step(10).unwrap();
    let count = allocations_here(|| sim.step(2_000).unwrap());
    assert_eq!(count, 0, "Simulator::step");

    let mut env = Env::new(Arc::new(EnvConfig::default())).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    env.reset(Some(3), &ResetOptions::default(), &mut obs)
        .unwrap();
    let action = [0.3f32, -0.2, 0.5];
    env.step(&action, &mut obs).unwrap();
    let count = allocations_here(|| {
        for _ in 0..20 {
            env.step(&action, &mut obs).unwrap();
        }
    });
    assert_eq!(count, 0, "Env::step");

    // Every irregular-sea task, with sensor noise and randomisation, through resets (after
    // the first, which sizes the sea's components).
    for id in &waveglider_env::tasks::ENV_IDS[2..] {
        let mut config = id.defaults();
        config.max_episode_steps = 4;
        config.sensor_noise = 1.0;
        config.randomize.insert("foil_lift".into(), [0.8, 1.2]);
        config.randomize.insert("stop_stiffness".into(), [0.9, 1.1]);
        let mut env = Env::new(Arc::new(config)).unwrap();
        assert_eq!(
            step_and_reset_allocations(&mut env),
            0,
            "{} step and reset",
            id.id
        );
    }

    // The env again through episode ends (3-step episodes and their resets).
    let short = EnvConfig {
        max_episode_steps: 3,
        ..EnvConfig::default()
    };
    let mut env = Env::new(Arc::new(short.clone())).unwrap();
    env.reset(Some(4), &ResetOptions::default(), &mut obs)
        .unwrap();
    env.step(&action, &mut obs).unwrap();
    let count = allocations_here(|| {
        for _ in 0..30 {
            let info = env.step(&action, &mut obs).unwrap();
            if info.terminated || info.truncated {
                env.reset(None, &ResetOptions::default(), &mut obs).unwrap();
            }
        }
    });
    assert_eq!(count, 0, "Env::step and Env::reset");

    // The batch, workers included, on one and two threads; 3-step episodes, so the steps
    // measured cross episode ends (SAME_STEP resets inside the step), plain and in chunks.
    const STEPS: u64 = 400;
    for threads in [1, 2] {
        let mut batch = Batch::new(short.clone(), 4, threads, AutoresetMode::SameStep).unwrap();
        batch
            .reset(Some(1), &ResetOptions::default(), None)
            .unwrap();
        let actions = [0.1f32; 12];
        let mut buffer = vec![0.0f32; 4 * OBS_DIM];
        batch.step_into(&actions, &mut buffer).unwrap();
        let count = allocations(|| {
            for k in 0..STEPS {
                if k % 2 == 0 {
                    batch.step_into(&actions, &mut buffer).unwrap();
                } else {
                    batch
                        .step_into_interruptible(&actions, &mut buffer, &mut || false)
                        .unwrap();
                }
            }
        });
        eprintln!("Batch::step_into on {threads} thread(s): {count} allocations in {STEPS} steps");
        assert!(
            count * 16 <= STEPS,
            "Batch::step_into on {threads} thread(s): {count} allocations in {STEPS} steps"
        );
    }
}

/// The tethered glider's step, alone and in the lane kernel's packs (after the first pack
/// step on this thread, which sizes its table of sea components), and its envs' steps
/// through resets allocate nothing.
#[test]
fn the_tethered_gliders_steps_do_not_allocate() {
    use waveglider_env::tethered::TETHERED_IDS;
    use waveglider_sim::simd::kernel;
    use waveglider_sim::vehicle::tethered::TetheredSimulator;
    let mut envs: Vec<Env<TetheredSimulator>> = Vec::new();
    for id in &TETHERED_IDS {
        let mut config = id.defaults();
        config.max_episode_steps = 4;
        config.sensor_noise = 1.0;
        let mut env: Env<TetheredSimulator> = Env::build(Arc::new(config)).unwrap();
        assert_eq!(
            step_and_reset_allocations(&mut env),
            0,
            "{} step and reset",
            id.id
        );
        envs.push(env);
    }
    let mut sims: Vec<TetheredSimulator> = (0..4)
        .map(|k| envs[k % envs.len()].simulator().clone())
        .collect();
    let count = allocations_here(|| sims[0].step(200).unwrap());
    assert_eq!(count, 0, "TetheredSimulator::step");
    let step_pack = |sims: &mut Vec<TetheredSimulator>, n: usize| {
        let mut it = sims.iter_mut();
        let mut pack: [Option<&mut TetheredSimulator>; 4] = std::array::from_fn(|_| it.next());
        for r in kernel::step_tethered_pack(&mut pack, n)
            .into_iter()
            .flatten()
        {
            r.unwrap();
        }
    };
    // The four share a pack (the lane kernel's path, not one after another).
    assert!(sims.iter().all(|s| sims[0].packable_with(s)));
    step_pack(&mut sims, 1);
    let count = allocations_here(|| step_pack(&mut sims, 200));
    assert_eq!(count, 0, "the tethered pack step");
}
