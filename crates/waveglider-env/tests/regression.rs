//! Old behaviour stays: rollouts of the paper's regular sea and of `WaveGlider-v0` hash to the
//! values recorded before the sea became its own module. A change of one bit anywhere in a
//! trajectory changes the hash.

use std::sync::Arc;

use waveglider_env::EnvConfig;
use waveglider_env::env::{Env, ResetOptions};
use waveglider_env::observation::OBS_DIM;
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
