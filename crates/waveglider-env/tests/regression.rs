//! Old behaviour stays: rollouts of the paper's regular sea and of every registered id hash to
//! the values recorded before a refactor (the sea as its own module; the tasks behind one
//! trait). A change of one bit anywhere in a trajectory changes the hash.

use std::sync::Arc;

use waveglider_env::EnvConfig;
use waveglider_env::env::{Env, ResetOptions};
use waveglider_env::observation::OBS_DIM;
use waveglider_env::tasks::ENV_IDS;
use waveglider_sim::params::BuoyancyModel;
use waveglider_sim::sim::Command;
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

/// FNV-1a over 64-bit words.
fn fnv(hash: &mut u64, word: u64) {
    for byte in word.to_le_bytes() {
        *hash ^= u64::from(byte);
        *hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
}

fn simulator_hash(config: Config) -> u64 {
    let mut sim = Simulator::new(config, DEFAULT_DT).unwrap();
    let mut hash = 0xcbf2_9ce4_8422_2325;
    for block in 0..40 {
        let l = (block % 7) as f64 * 0.15;
        let command = Command {
            limits: [l, 1.2 - l],
            thrust: (block % 3) as f64 * 0.7,
            rudder: 0.0,
        };
        sim.set_command(command).unwrap();
        sim.step(250).unwrap();
        // The quantities the state had before the rudder was added, in their order.
        for v in &sim.state().to_array()[..22] {
            fnv(&mut hash, v.to_bits());
        }
    }
    hash
}

fn env_hash(seed: u64) -> u64 {
    let mut env = Env::new(Arc::new(EnvConfig::default())).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    env.reset(Some(seed), &ResetOptions::default(), &mut obs)
        .unwrap();
    let mut hash = 0xcbf2_9ce4_8422_2325;
    for t in 0..240 {
        let x = (t * 17 + seed as usize * 5) as f32;
        let action = [(x * 0.37).sin(), (x * 0.23).cos(), (x * 0.11).sin()];
        let info = env.step(&action, &mut obs).unwrap();
        for v in obs {
            fnv(&mut hash, u64::from(v.to_bits()));
        }
        fnv(&mut hash, info.reward.to_bits());
        if info.terminated || info.truncated {
            break;
        }
    }
    hash
}

#[test]
fn the_papers_regular_sea_is_bitwise_unchanged() {
    let mut strip = Config::default();
    strip.hull.buoyancy_model = BuoyancyModel::Strip;
    assert_eq!(simulator_hash(Config::default()), 0x113e_19ad_4ce2_98b2);
    assert_eq!(
        simulator_hash(Config::paper_literal()),
        0x0842_874f_1cdf_0313
    );
    assert_eq!(simulator_hash(strip), 0x33b3_c659_2be4_af0e);
}

#[test]
fn wave_glider_v0_rollouts_are_bitwise_unchanged() {
    assert_eq!(env_hash(0), 0x6ba4_bad5_b684_ba12);
    assert_eq!(env_hash(1), 0xf89f_7582_027e_a967);
    assert_eq!(env_hash(7), 0xea11_ae43_0d0b_afdd);
}

/// A rollout of the registered id `index`: 260 steps of varying actions with sensor noise and
/// two randomised factors on the irregular-sea ids, each episode ended by a reset, the state
/// saved at step 100 and put back at step 150; every observation, reward, reward term,
/// distance, waypoint index and end hashed.
fn id_hash(index: usize, seed: u64) -> u64 {
    let id = ENV_IDS[index];
    let mut table = toml::Table::new();
    let sea = id.task.name() != "UpwaveV0";
    if sea {
        table.insert("sensor_noise".into(), toml::Value::Float(1.0));
        let mut r = toml::Table::new();
        let range =
            |a: f64, b: f64| toml::Value::Array(vec![toml::Value::Float(a), toml::Value::Float(b)]);
        r.insert("hull_damping".into(), range(0.8, 1.2));
        r.insert("foil_lift".into(), range(0.9, 1.1));
        table.insert("randomize".into(), toml::Value::Table(r));
        table.insert("max_episode_steps".into(), toml::Value::Integer(120));
    } else {
        table.insert("max_episode_steps".into(), toml::Value::Integer(90));
    }
    let vehicle = waveglider_sim::Preset::from_name(id.default_vehicle())
        .unwrap()
        .config();
    let config = id.config(table, vehicle).unwrap();
    let mut env = Env::new(Arc::new(config)).unwrap();
    rollout_hash(&mut env, seed)
}

/// The rollout `id_hash` describes, of a built env of any vehicle.
fn rollout_hash<B: waveglider_env::tasks::Registered>(env: &mut Env<B>, seed: u64) -> u64 {
    let mut obs = [0.0f32; 64];
    let n = env.obs_dim();
    let a = env.action_dim();
    env.reset(Some(seed), &ResetOptions::default(), &mut obs[..n])
        .unwrap();
    let mut hash = 0xcbf2_9ce4_8422_2325;
    let mut saved = None;
    for t in 0..260usize {
        if t == 100 {
            saved = Some(env.state());
        }
        if t == 150 {
            env.set_state(saved.as_ref().unwrap()).unwrap();
            env.observe(&mut obs[..n]);
        }
        let x = (t * 13 + seed as usize * 7) as f32;
        let action: Vec<f32> = (0..a)
            .map(|k| (x * (0.31 + 0.07 * k as f32)).sin())
            .collect();
        let info = env.step(&action, &mut obs[..n]).unwrap();
        for v in &obs[..n] {
            fnv(&mut hash, u64::from(v.to_bits()));
        }
        for v in [info.reward, info.progress_m, info.energy_j, info.distance_m] {
            fnv(&mut hash, v.to_bits());
        }
        for v in info.terms {
            fnv(&mut hash, v.to_bits());
        }
        fnv(&mut hash, u64::from(info.waypoint));
        fnv(&mut hash, u64::from(info.termination.code()));
        fnv(&mut hash, u64::from(info.elapsed_steps));
        if info.terminated || info.truncated {
            env.reset(None, &ResetOptions::default(), &mut obs[..n])
                .unwrap();
            for v in &obs[..n] {
                fnv(&mut hash, u64::from(v.to_bits()));
            }
        }
    }
    hash
}

/// Recorded before the tasks became one file each behind the `Task` trait.
#[test]
fn every_ids_rollouts_are_bitwise_unchanged() {
    let expected = [
        (
            "WaveGlider-v0",
            0x64d1_db6a_81e9_4d9f,
            0xa5b1_b288_86b4_818c,
        ),
        (
            "WaveGliderWings-v0",
            0x4de5_0afd_fee6_ca30,
            0x6fe5_448e_ed27_1436,
        ),
        (
            "WaveGlider-v1",
            0x8ab4_61e2_d75d_420e,
            0x8184_5b7a_6e77_42bd,
        ),
        (
            "WaveGliderWings-v1",
            0x4653_add6_4d36_0e3e,
            0xebf0_8533_5338_98f8,
        ),
        (
            "WaveGliderWaypoint-v0",
            0x0750_381b_e7c1_68f5,
            0x4a43_fa16_cb59_7fe9,
        ),
        (
            "WaveGliderStation-v0",
            0x36b0_7368_35f0_b2f4,
            0x029d_380d_3499_664b,
        ),
    ];
    // The first six ids, in registry order; the fast ids follow them.
    assert!(ENV_IDS.len() > expected.len());
    for (index, (id, seed3, seed11)) in expected.into_iter().enumerate() {
        assert_eq!(ENV_IDS[index].id, id);
        assert_eq!(id_hash(index, 3), seed3, "{id}, seed 3");
        assert_eq!(id_hash(index, 11), seed11, "{id}, seed 11");
    }
}

/// The fast ids' rollouts, pinned when they were added (any change to their physics, task or
/// numerics shows here and needs a new id).
#[test]
fn the_fast_ids_rollouts_are_pinned() {
    let expected: [(&str, u64, u64); 4] = [
        (
            "WaveGlider-v2",
            0x67e6_a0aa_18e2_fc94,
            0x7a79_757b_75a5_ea65,
        ),
        (
            "WaveGliderWings-v2",
            0xe648_a453_ced3_beb9,
            0xbfc2_2664_3854_f4a5,
        ),
        (
            "WaveGliderWaypoint-v1",
            0x1fa5_34a1_c2f0_4448,
            0x8d0e_8a5b_c54c_a274,
        ),
        (
            "WaveGliderStation-v1",
            0x00b0_e6e4_6d77_b7b7,
            0xa4e5_9ef6_6732_8834,
        ),
    ];
    let mut got = Vec::new();
    for (id, _, _) in expected {
        let index = ENV_IDS.iter().position(|e| e.id == id).expect("registered");
        got.push((id, id_hash(index, 3), id_hash(index, 11)));
    }
    for (e, g) in expected.iter().zip(&got) {
        assert_eq!(e, g, "{got:#x?}");
    }
}

/// The fast ids step bitwise the same on the scalar and the lane kernel and on any thread
/// count (the split integrator's substeps and the incremental sea's probes run per lane).
#[test]
fn the_fast_ids_are_bitwise_the_same_across_kernels_and_threads() {
    use waveglider_env::batch::{AutoresetMode, Batch, Kernel};
    for id in ENV_IDS.iter().filter(|e| e.vehicle.is_some()) {
        let mut config = id.defaults();
        config.sensor_noise = 1.0;
        config.max_episode_steps = 25;
        let run = |kernel: Kernel, threads: usize| {
            let mut batch =
                Batch::new(config.clone(), 7, threads, AutoresetMode::NextStep).unwrap();
            batch.set_kernel(kernel);
            batch
                .reset(Some(4), &ResetOptions::default(), None)
                .unwrap();
            let a = batch.action_dim();
            let mut trace = Vec::new();
            for t in 0..40usize {
                let actions: Vec<f32> = (0..7 * a)
                    .map(|i| (((i * 13 + t * 7) % 29) as f32 / 14.0) - 1.0)
                    .collect();
                batch.step(&actions).unwrap();
                trace.extend(batch.observations().iter().map(|v| v.to_bits()));
            }
            trace
        };
        let reference = run(Kernel::Scalar, 1);
        assert_eq!(run(Kernel::Auto, 1), reference, "{}", id.id);
        assert_eq!(run(Kernel::Auto, 2), reference, "{}", id.id);
        assert_eq!(run(Kernel::Scalar, 2), reference, "{}", id.id);
    }
}

/// A rollout of tethered id `index` from `seed` (sensor noise on, 120-step episodes, a
/// state saved at step 100 and put back at step 150) hashed as [`id_hash`] hashes one.
fn tethered_hash(index: usize, seed: u64) -> u64 {
    use waveglider_env::tethered::TETHERED_IDS;
    let mut config = TETHERED_IDS[index].defaults();
    config.sensor_noise = 1.0;
    config.max_episode_steps = 120;
    let mut env: Env<waveglider_sim::vehicle::tethered::TetheredSimulator> =
        Env::build(Arc::new(config)).unwrap();
    rollout_hash(&mut env, seed)
}

/// A hash of the platform's maths the tethered glider calls (the paper vehicle's has its
/// own trigonometry): `f64::sin_cos` over its wings' and rudder's angles and its start
/// attitudes, `powf(1.5)` over its thrusts, and the `atan2` and `asin` of its headings and
/// roll–pitch–yaw; its bits are those of this platform's maths library.
fn platform_maths() -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325;
    for i in 0..4096 {
        let x = -3.2 + 6.4 * f64::from(i) / 4096.0;
        let (s, c) = x.sin_cos();
        for v in [s, c, s.atan2(c), (0.99 * s).asin()] {
            fnv(&mut hash, v.to_bits());
        }
    }
    for i in 0..1024 {
        fnv(
            &mut hash,
            (20.0 * f64::from(i) / 1024.0).powf(1.5).to_bits(),
        );
    }
    hash
}

/// The tethered ids' rollouts, pinned when they had landed (before their physics was
/// written over the lane type): a change of one bit shows here and needs a new id. The
/// hashes were recorded on x86-64 with glibc; where the platform's maths give other bits
/// (`platform_maths`), so do the rollouts, and only the lane kernel's and the threads'
/// equality below holds.
#[test]
fn the_tethered_ids_rollouts_are_pinned() {
    let maths = platform_maths();
    if maths != 0x3794_5a77_56b5_a0d9 {
        eprintln!(
            "the platform's sin/cos, atan2, asin or pow differ from the recording's \
             ({maths:#x}): the tethered ids' pinned hashes do not apply here"
        );
        return;
    }
    let expected: [(&str, u64, u64); 3] = [
        (
            "WaveGliderTethered-v0",
            0xfa22_da7e_76a5_f670,
            0xd7ab_0bc4_4cde_536c,
        ),
        (
            "WaveGliderTetheredWaypoint-v0",
            0x81cf_a5c2_5485_8da9,
            0x0e84_f22b_7c51_7063,
        ),
        (
            "WaveGliderTetheredStation-v0",
            0xe685_6396_c03c_8fdc,
            0xc386_de7c_22e5_62ea,
        ),
    ];
    let got: Vec<(&str, u64, u64)> = expected
        .iter()
        .enumerate()
        .map(|(i, (id, _, _))| (*id, tethered_hash(i, 3), tethered_hash(i, 11)))
        .collect();
    for (e, g) in expected.iter().zip(&got) {
        assert_eq!(e, g, "{got:#x?}");
    }
}

/// The tethered ids step bitwise the same on the scalar and the lane kernel and on any
/// thread count (their packs sum each lane's sea in lanes).
#[test]
fn the_tethered_ids_are_bitwise_the_same_across_kernels_and_threads() {
    use waveglider_env::batch::{AutoresetMode, Batch, Kernel};
    use waveglider_env::tethered::TETHERED_IDS;
    use waveglider_sim::vehicle::tethered::TetheredSimulator;
    for id in TETHERED_IDS.iter() {
        let mut config = id.defaults();
        config.sensor_noise = 1.0;
        config.max_episode_steps = 25;
        let run = |kernel: Kernel, threads: usize| {
            let mut batch: Batch<TetheredSimulator> =
                Batch::build(config.clone(), 7, threads, AutoresetMode::NextStep).unwrap();
            batch.set_kernel(kernel);
            batch
                .reset(Some(4), &ResetOptions::default(), None)
                .unwrap();
            let a = batch.action_dim();
            let mut trace = Vec::new();
            for t in 0..40usize {
                let actions: Vec<f32> = (0..7 * a)
                    .map(|i| (((i * 13 + t * 7) % 29) as f32 / 14.0) - 1.0)
                    .collect();
                batch.step(&actions).unwrap();
                trace.extend(batch.observations().iter().map(|v| v.to_bits()));
            }
            trace
        };
        let reference = run(Kernel::Scalar, 1);
        assert_eq!(run(Kernel::Auto, 1), reference, "{}", id.id);
        assert_eq!(run(Kernel::Auto, 2), reference, "{}", id.id);
        assert_eq!(run(Kernel::Scalar, 2), reference, "{}", id.id);
    }
}
