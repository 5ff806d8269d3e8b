//! The task's contracts: seeding, reset options, reward bookkeeping, episode end, and the
//! batch's autoreset and bitwise determinism across threads and splits.

use std::sync::Arc;

use waveglider_env::batch::{AutoresetMode, Batch};
use waveglider_env::env::{Env, ResetOptions};
use waveglider_env::observation::OBS_DIM;
use waveglider_env::{EnvConfig, EnvError};

fn short_config(steps: u32) -> EnvConfig {
    EnvConfig {
        max_episode_steps: steps,
        ..EnvConfig::default()
    }
}

/// A deterministic, varied action for env `i` at step `t`.
fn action(i: usize, t: usize) -> [f32; 3] {
    let x = (i * 31 + t * 17) as f32;
    [(x * 0.37).sin(), (x * 0.23).cos(), (x * 0.11).sin()]
}

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn same_seed_same_episode_other_seed_other_sea() {
    let run = |seed| {
        let mut env = Env::new(Arc::new(short_config(8))).unwrap();
        let mut obs = [0.0f32; OBS_DIM];
        env.reset(Some(seed), &ResetOptions::default(), &mut obs)
            .unwrap();
        let mut trace = bits(&obs);
        for t in 0..8 {
            let info = env.step(&action(0, t), &mut obs).unwrap();
            trace.extend(bits(&obs));
            trace.push(info.reward.to_bits() as u32);
        }
        (trace, env.sea())
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3).1, run(4).1);
}

#[test]
fn reset_options_fix_the_sea_and_are_validated() {
    let mut env = Env::new(Arc::new(EnvConfig::default())).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    let opts = ResetOptions::default()
        .with("amplitude", 0.2)
        .with("frequency", 2.0)
        .with("phase", 1.0);
    env.reset(Some(1), &opts, &mut obs).unwrap();
    let sea = env.sea();
    assert_eq!((sea.amplitude, sea.frequency, sea.phase), (0.2, 2.0, 1.0));
    assert_eq!(obs[20], 0.2);
    assert_eq!(obs[21], 2.0);
    let k = env.simulator().sea().regular().unwrap().wavenumber;
    assert!((k - 4.0 / 9.81).abs() < 1e-12, "dispersion: {k}");
    let bad = ResetOptions::default().with("amplitude", 1.5);
    assert!(matches!(
        env.reset(None, &bad, &mut obs),
        Err(EnvError::ResetOption {
            name: "amplitude",
            ..
        })
    ));
}

#[test]
fn reward_is_progress_minus_priced_energy_and_progress_is_displacement() {
    let mut env = Env::new(Arc::new(EnvConfig::default())).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    env.reset(Some(5), &ResetOptions::default(), &mut obs)
        .unwrap();
    let x0 = env.simulator().state().position.x;
    let mut total = 0.0;
    for t in 0..20 {
        let before = env.simulator().state().position.x;
        let info = env.step(&action(1, t), &mut obs).unwrap();
        let after = env.simulator().state().position.x;
        assert_eq!(info.progress_m, -(after - before));
        let w = env.config().energy_weight;
        assert!((info.reward - (info.progress_m - w * info.energy_j)).abs() < 1e-15);
        assert!(info.energy_j >= 0.0);
        total += info.progress_m;
    }
    let x1 = env.simulator().state().position.x;
    assert!((total + (x1 - x0)).abs() < 1e-12);
}

#[test]
fn episode_truncates_at_its_length_and_must_be_reset() {
    let mut env = Env::new(Arc::new(short_config(3))).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    assert_eq!(env.step(&[0.0; 3], &mut obs), Err(EnvError::NotReset));
    env.reset(Some(0), &ResetOptions::default(), &mut obs)
        .unwrap();
    let flags: Vec<_> = (0..3)
        .map(|t| {
            let i = env.step(&action(2, t), &mut obs).unwrap();
            (i.terminated, i.truncated, i.elapsed_steps)
        })
        .collect();
    assert_eq!(
        flags,
        vec![(false, false, 1), (false, false, 2), (false, true, 3)]
    );
    assert_eq!(env.step(&[0.0; 3], &mut obs), Err(EnvError::NotReset));
}

#[test]
fn wings_only_variant_takes_two_actions_and_never_thrusts() {
    let config = EnvConfig {
        propeller: false,
        ..EnvConfig::default()
    };
    let mut env = Env::new(Arc::new(config)).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    env.reset(Some(0), &ResetOptions::default(), &mut obs)
        .unwrap();
    assert!(matches!(
        env.step(&[0.0; 3], &mut obs),
        Err(EnvError::ActionShape {
            expected: 2,
            got: 3
        })
    ));
    let info = env.step(&[1.0, 1.0], &mut obs).unwrap();
    assert_eq!(info.energy_j, 0.0);
    assert_eq!(obs[17], 0.0);
}

/// Runs a batch for `steps` steps and returns every output, bit for bit.
fn batch_trace(n: usize, threads: usize, mode: AutoresetMode, seed: u64, steps: usize) -> Vec<u64> {
    let mut b = Batch::new(short_config(5), n, threads, mode).unwrap();
    b.reset(Some(seed), &ResetOptions::default(), None).unwrap();
    let mut out: Vec<u64> = bits(b.observations()).into_iter().map(u64::from).collect();
    for t in 0..steps {
        let actions: Vec<f32> = (0..n).flat_map(|i| action(i, t)).collect();
        b.step(&actions).unwrap();
        out.extend(bits(b.observations()).into_iter().map(u64::from));
        for s in b.slots() {
            out.push(s.info.reward.to_bits());
            out.push(u64::from(s.info.terminated) | u64::from(s.info.truncated) << 1);
        }
    }
    out
}

#[test]
fn batch_is_bitwise_identical_for_any_thread_count() {
    for mode in [AutoresetMode::NextStep, AutoresetMode::SameStep] {
        let one = batch_trace(6, 1, mode, 11, 12);
        assert_eq!(one, batch_trace(6, 2, mode, 11, 12));
        assert_eq!(one, batch_trace(6, 8, mode, 11, 12));
    }
}

#[test]
fn batch_rows_equal_single_envs_seeded_seed_plus_i() {
    // Splitting a batch changes nothing: env i of a batch seeded s is a single env seeded s+i.
    let mut b = Batch::new(short_config(5), 4, 2, AutoresetMode::SameStep).unwrap();
    b.reset(Some(100), &ResetOptions::default(), None).unwrap();
    let mut singles: Vec<Env> = (0..4)
        .map(|_| Env::new(Arc::new(short_config(5))).unwrap())
        .collect();
    let mut obs = vec![[0.0f32; OBS_DIM]; 4];
    for (i, e) in singles.iter_mut().enumerate() {
        e.reset(Some(100 + i as u64), &ResetOptions::default(), &mut obs[i])
            .unwrap();
    }
    for t in 0..11 {
        let actions: Vec<f32> = (0..4).flat_map(|i| action(i, t)).collect();
        b.step(&actions).unwrap();
        for i in 0..4 {
            let info = singles[i].step(&action(i, t), &mut obs[i]).unwrap();
            let slot = b.slots()[i];
            assert_eq!(slot.info.reward.to_bits(), info.reward.to_bits());
            assert_eq!(slot.has_final, info.truncated || info.terminated);
            if slot.has_final {
                let row = &b.final_observations()[i * OBS_DIM..(i + 1) * OBS_DIM];
                assert_eq!(bits(row), bits(&obs[i]), "final obs of env {i}");
                singles[i]
                    .reset(None, &ResetOptions::default(), &mut obs[i])
                    .unwrap();
            }
            let row = &b.observations()[i * OBS_DIM..(i + 1) * OBS_DIM];
            assert_eq!(bits(row), bits(&obs[i]), "env {i} step {t}");
        }
    }
}

#[test]
fn next_step_autoreset_resets_on_the_following_step() {
    let mut b = Batch::new(short_config(2), 2, 1, AutoresetMode::NextStep).unwrap();
    b.reset(Some(0), &ResetOptions::default(), None).unwrap();
    let actions = [0.0f32; 6];
    b.step(&actions).unwrap();
    b.step(&actions).unwrap();
    assert!(b.slots().iter().all(|s| s.info.truncated));
    b.step(&actions).unwrap();
    for s in b.slots() {
        assert!(s.was_reset);
        assert_eq!(s.info.reward, 0.0);
        assert!(!s.info.terminated && !s.info.truncated);
    }
    assert!(
        b.envs()
            .iter()
            .all(|e| e.elapsed_steps() == 0 && e.is_ready())
    );
    b.step(&actions).unwrap();
    assert!(
        b.slots()
            .iter()
            .all(|s| !s.was_reset && s.info.elapsed_steps == 1)
    );
}

#[test]
fn batch_rejects_bad_actions_before_moving() {
    let mut b = Batch::new(short_config(5), 2, 1, AutoresetMode::NextStep).unwrap();
    b.reset(Some(0), &ResetOptions::default(), None).unwrap();
    let before = b.observations().to_vec();
    let mut actions = [0.0f32; 6];
    actions[4] = f32::NAN;
    assert!(matches!(
        b.step(&actions),
        Err(EnvError::NonFiniteBatchAction {
            env: 1,
            component: 1,
            ..
        })
    ));
    assert!(matches!(
        b.step(&actions[..5]),
        Err(EnvError::ActionShape {
            expected: 6,
            got: 5
        })
    ));
    assert_eq!(b.observations(), &before[..]);
}

#[test]
fn state_round_trip_is_bitwise() {
    let mut env = Env::new(Arc::new(EnvConfig::default())).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    env.reset(Some(9), &ResetOptions::default(), &mut obs)
        .unwrap();
    env.step(&action(0, 0), &mut obs).unwrap();
    let saved = env.state();
    let mut a = [0.0f32; OBS_DIM];
    let first = env.step(&action(0, 1), &mut a).unwrap();
    let mut other = Env::new(Arc::new(EnvConfig::default())).unwrap();
    other.set_state(&saved).unwrap();
    let mut b = [0.0f32; OBS_DIM];
    let second = other.step(&action(0, 1), &mut b).unwrap();
    assert_eq!(first, second);
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(env.state(), other.state());
}

#[test]
fn step_into_a_caller_buffer_is_step_bit_for_bit() {
    for mode in [AutoresetMode::NextStep, AutoresetMode::SameStep] {
        let mut own = Batch::new(short_config(3), 3, 2, mode).unwrap();
        let mut into = Batch::new(short_config(3), 3, 2, mode).unwrap();
        own.reset(Some(9), &ResetOptions::default(), None).unwrap();
        into.reset(Some(9), &ResetOptions::default(), None).unwrap();
        let mut buffer = vec![0.0f32; 3 * OBS_DIM];
        for t in 0..8 {
            let actions: Vec<f32> = (0..3).flat_map(|i| action(i, t)).collect();
            own.step(&actions).unwrap();
            into.step_into(&actions, &mut buffer).unwrap();
            assert_eq!(bits(own.observations()), bits(&buffer), "{mode:?} step {t}");
            assert_eq!(own.slots(), into.slots());
            assert_eq!(
                bits(own.final_observations()),
                bits(into.final_observations())
            );
        }
        let mut short = vec![0.0f32; 2 * OBS_DIM];
        let actions = vec![0.0f32; 9];
        assert!(matches!(
            into.step_into(&actions, &mut short),
            Err(EnvError::InvalidState(_))
        ));
    }
}

#[test]
fn an_interrupted_batch_step_is_undone_and_a_completed_one_is_bitwise_the_plain_step() {
    // Enough envs for several chunks on 2 threads (64 each), 4-step episodes so that the
    // steps cross episode ends in both autoreset modes.
    let n = 5 * 64;
    for mode in [AutoresetMode::NextStep, AutoresetMode::SameStep] {
        let make = || {
            let mut b = Batch::new(short_config(4), n, 2, mode).unwrap();
            b.reset(Some(9), &ResetOptions::default(), None).unwrap();
            b
        };
        let (mut plain, mut chunked) = (make(), make());
        assert_eq!(chunked.interrupt_chunk_envs(), 128);
        let mut out_plain = vec![0.0f32; n * OBS_DIM];
        let mut out_chunked = out_plain.clone();
        let actions: Vec<f32> = (0..n * 3).map(|i| ((i % 7) as f32 - 3.0) / 3.0).collect();
        for step in 0..6 {
            // An interruption after the first chunk: nothing moves.
            let states: Vec<_> = chunked.envs().iter().map(|e| e.state()).collect();
            let (slots, obs) = (chunked.slots().to_vec(), out_chunked.clone());
            let mut calls = 0;
            let e = chunked
                .step_into_interruptible(&actions, &mut out_chunked, &mut || {
                    calls += 1;
                    true
                })
                .unwrap_err();
            assert_eq!(e, EnvError::Interrupted);
            assert_eq!(calls, 1);
            let after: Vec<_> = chunked.envs().iter().map(|e| e.state()).collect();
            assert_eq!(after, states, "step {step}");
            assert_eq!(chunked.slots(), &slots[..]);
            assert_eq!(out_chunked, obs);
            // Then the step in chunks, bitwise the plain step.
            plain.step_into(&actions, &mut out_plain).unwrap();
            chunked
                .step_into_interruptible(&actions, &mut out_chunked, &mut || false)
                .unwrap();
            assert_eq!(out_plain, out_chunked, "step {step}");
            assert_eq!(plain.slots(), chunked.slots());
            assert_eq!(plain.final_observations(), chunked.final_observations());
        }
    }
}

#[test]
fn an_interrupted_batch_reset_is_undone_and_a_completed_one_is_bitwise_the_plain_reset() {
    use waveglider_env::batch::RESET_CHUNK_ENVS_PER_THREAD;
    let n = 2 * RESET_CHUNK_ENVS_PER_THREAD + 5; // three chunks on one thread
    let make = || Batch::new(short_config(4), n, 1, AutoresetMode::NextStep).unwrap();
    let (mut plain, mut chunked) = (make(), make());
    for seed in [Some(3), None] {
        let states: Vec<_> = chunked.envs().iter().map(|e| e.state()).collect();
        let obs = chunked.observations().to_vec();
        let mut calls = 0;
        let e = chunked
            .reset_interruptible(seed, &ResetOptions::default(), None, &mut || {
                calls += 1;
                calls == 2
            })
            .unwrap_err();
        assert_eq!((e, calls), (EnvError::Interrupted, 2));
        let after: Vec<_> = chunked.envs().iter().map(|e| e.state()).collect();
        assert_eq!(after, states);
        assert_eq!(chunked.observations(), &obs[..]);
        plain.reset(seed, &ResetOptions::default(), None).unwrap();
        chunked
            .reset_interruptible(seed, &ResetOptions::default(), None, &mut || false)
            .unwrap();
        assert_eq!(plain.observations(), chunked.observations());
        let (p, c): (Vec<_>, Vec<_>) = (
            plain.envs().iter().map(|e| e.state()).collect(),
            chunked.envs().iter().map(|e| e.state()).collect(),
        );
        assert_eq!(p, c);
    }
}

#[test]
fn episodes_round_trip_and_bad_ones_are_refused() {
    use waveglider_env::draw::Episode;
    let id = waveglider_env::tasks::env_id("WaveGliderWaypoint-v0").unwrap();
    let mut config = id.defaults();
    config.randomize.insert("hull_damping".into(), [0.5, 1.5]);
    let mut env = Env::new(Arc::new(config)).unwrap();
    let mut obs = vec![0.0f32; env.obs_dim()];
    env.reset(Some(9), &ResetOptions::default(), &mut obs)
        .unwrap();
    let e = *env.episode();
    assert_eq!(e.waypoint_count, 4);
    assert!(e.sea_seed > 0 && e.perturbation.hull_damping != 1.0);
    assert_eq!(Episode::from_array(&e.to_array()).unwrap(), e);
    let mut bad = e.to_array();
    bad[8] = 65536.0 * 9.0;
    assert!(
        Episode::from_array(&bad)
            .unwrap_err()
            .contains("episode[8]")
    );
    // A saved env continues bitwise.
    let action = [0.1f32, -0.3, 0.2, 0.4];
    for _ in 0..3 {
        env.step(&action, &mut obs).unwrap();
    }
    let saved = env.state();
    let mut other = env.clone();
    let a: Vec<_> = (0..5)
        .map(|_| env.step(&action, &mut obs).unwrap())
        .collect();
    other.set_state(&saved).unwrap();
    let mut obs2 = vec![0.0f32; other.obs_dim()];
    let b: Vec<_> = (0..5)
        .map(|_| other.step(&action, &mut obs2).unwrap())
        .collect();
    assert_eq!(a, b);
    assert_eq!(obs, obs2);
}

#[test]
fn bad_randomisation_and_unknown_arguments_are_refused_by_name() {
    let id = waveglider_env::tasks::env_id("WaveGlider-v1").unwrap();
    let mut config = id.defaults();
    config
        .randomize
        .insert("stop_stiffness".into(), [0.5, 20.0]);
    let e = Env::new(Arc::new(config.clone())).unwrap_err().to_string();
    assert!(e.contains("randomize.stop_stiffness[1]"), "{e}");
    config.randomize.clear();
    config.randomize.insert("added_mass".into(), [0.9, 1.1]);
    let e = Env::new(Arc::new(config)).unwrap_err().to_string();
    assert!(e.contains("randomize") && e.contains("added_mass"), "{e}");
    let mut t = toml::Table::new();
    t.insert("amplitude_range_m".into(), toml::Value::Array(vec![]));
    let e = id
        .config(t, waveglider_sim::Config::stabilised())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("amplitude_range_m") && e.contains("WaveGlider-v1"),
        "{e}"
    );
    // The v0 ids take none of the new arguments.
    let mut t = toml::Table::new();
    t.insert("sensor_noise".into(), toml::Value::Float(1.0));
    assert!(
        waveglider_env::tasks::ENV_IDS[0]
            .config(t, waveglider_sim::Config::default())
            .is_err()
    );
}
