//! The batch's lane kernel (`Kernel::Auto`) gives every env the bits of the scalar kernel, on
//! every registered id, in both autoreset modes, for batch sizes that leave packs partly
//! empty, on one and two threads, through episode ends, resets and domain randomisation.
//! Run in release mode.

use waveglider_env::EnvConfig;
use waveglider_env::batch::{AutoresetMode, Batch, Kernel};
use waveglider_env::env::ResetOptions;
use waveglider_env::tasks::ENV_IDS;
use waveglider_sim::Preset;

/// A short-episode config of the id (so that episodes end at different steps).
fn config(id: usize, max_steps: u32) -> EnvConfig {
    let mut table = toml::Table::new();
    table.insert(
        "max_episode_steps".into(),
        toml::Value::Integer(i64::from(max_steps)),
    );
    // The id's own vehicle (the fast ids': the fast numerics).
    let vehicle = Preset::from_name(ENV_IDS[id].default_vehicle())
        .unwrap()
        .config();
    ENV_IDS[id].config(table, vehicle).expect("a valid config")
}

/// A deterministic, varied action in [−1, 1] for env `i` at step `t`.
fn action(i: usize, t: usize, k: usize) -> f32 {
    let x = (i * 31 + t * 17 + k * 7) as f32;
    (x * 0.37).sin()
}

/// Every output of `steps` batch steps, bit for bit.
fn trace(
    id: usize,
    kernel: Kernel,
    n: usize,
    threads: usize,
    mode: AutoresetMode,
    steps: usize,
) -> Vec<u64> {
    let cfg = config(id, 7 + (id as u32 % 3) * 4);
    let mut b = Batch::new(cfg, n, threads, mode).unwrap();
    b.set_kernel(kernel);
    assert_eq!(b.kernel(), kernel);
    b.reset(Some(40 + id as u64), &ResetOptions::default(), None)
        .unwrap();
    let a = b.action_dim();
    let mut out: Vec<u64> = b
        .observations()
        .iter()
        .map(|v| u64::from(v.to_bits()))
        .collect();
    for t in 0..steps {
        let actions: Vec<f32> = (0..n * a).map(|j| action(j / a, t, j % a)).collect();
        b.step(&actions).unwrap();
        out.extend(b.observations().iter().map(|v| u64::from(v.to_bits())));
        out.extend(
            b.final_observations()
                .iter()
                .map(|v| u64::from(v.to_bits())),
        );
        for s in b.slots() {
            out.push(s.info.reward.to_bits());
            out.push(s.info.energy_j.to_bits());
            out.push(
                u64::from(s.info.terminated)
                    | u64::from(s.info.truncated) << 1
                    | u64::from(s.has_final) << 2
                    | u64::from(s.was_reset) << 3,
            );
        }
    }
    out
}

#[test]
fn the_lane_kernel_is_the_scalar_kernel_bit_for_bit_on_every_id() {
    for (id, env_id) in ENV_IDS.iter().enumerate() {
        for mode in [AutoresetMode::NextStep, AutoresetMode::SameStep] {
            let scalar = trace(id, Kernel::Scalar, 6, 1, mode, 30);
            for (n_threads, label) in [(1, "one thread"), (2, "two threads")] {
                let packed = trace(id, Kernel::Auto, 6, n_threads, mode, 30);
                assert!(
                    scalar == packed,
                    "{} {mode:?} {label}: the lane kernel differs",
                    env_id.id
                );
            }
        }
    }
}

#[test]
fn any_batch_size_and_split_gives_the_same_envs() {
    // Env i of a batch is the same env whatever the batch size (packs of 4 with a partial
    // last pack, or a lone env).
    for n in [1usize, 3, 5, 9] {
        let small = trace(1, Kernel::Auto, n, 2, AutoresetMode::SameStep, 12);
        let big = trace(1, Kernel::Auto, 9, 2, AutoresetMode::SameStep, 12);
        let scalar = trace(1, Kernel::Scalar, n, 1, AutoresetMode::SameStep, 12);
        assert_eq!(small, scalar, "n = {n}");
        // The first n envs' first observations agree with the big batch's.
        let d = Batch::new(config(1, 7), 1, 1, AutoresetMode::SameStep)
            .unwrap()
            .obs_dim();
        assert_eq!(small[..n * d], big[..n * d], "n = {n}");
    }
}

#[test]
fn kernel_names_round_trip_and_resolve() {
    for name in Kernel::NAMES {
        assert_eq!(Kernel::from_name(name).unwrap().name(), name);
    }
    assert!(Kernel::from_name("simd").is_none());
    assert_eq!(Kernel::Scalar.resolved(), "scalar");
    assert!(Kernel::Auto.resolved().ends_with("x4"));
}
