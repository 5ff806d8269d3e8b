//! Episode return in the nominal sea for constant thrust levels and energy weights: the
//! calculation behind the default `energy_weight`.
//!
//! `cargo run --release -p waveglider-env --example thrust_price`

use std::sync::Arc;

use waveglider_env::EnvConfig;
use waveglider_env::env::{Env, ResetOptions};
use waveglider_env::observation::OBS_DIM;

fn main() {
    let options = ResetOptions::default()
        .with("amplitude", 0.25)
        .with("frequency", 2.5)
        .with("phase", 0.0);
    println!("thrust_N  progress_m  energy_J  mean_speed_m_s  power_W  return");
    for thrust in [0.0, 0.25, 0.5, 1.0, 1.5, 2.0] {
        // Heading straight into the waves (the paper's symmetric start): with start noise the
        // fixed-limit glider turns toward beam seas within the episode.
        let config = EnvConfig {
            start_noise_yaw_deg: 0.0,
            start_noise_joint_deg: 0.0,
            start_noise_z_m: 0.0,
            ..EnvConfig::default()
        };
        let mut env = Env::new(Arc::new(config)).unwrap();
        let mut obs = [0.0f32; OBS_DIM];
        env.reset(Some(0), &options, &mut obs).unwrap();
        let limit = (2.0 * 20.0 / 70.0 - 1.0) as f32;
        let a = [limit, limit, (2.0 * thrust / 2.0 - 1.0) as f32];
        let (mut progress, mut energy) = (0.0, 0.0);
        loop {
            let info = env.step(&a, &mut obs).unwrap();
            progress += info.progress_m;
            energy += info.energy_j;
            if info.terminated || info.truncated {
                break;
            }
        }
        println!(
            "{thrust:8.2}  {progress:10.3}  {energy:8.2}  {:14.4}  {:7.3}  {:6.3}",
            progress / 60.0,
            energy / 60.0,
            progress - env.config().energy_weight * energy
        );
    }
}
