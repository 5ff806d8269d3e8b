//! Steps a batch of one registered id for a number of env steps (lane kernel, one thread),
//! for whole-process timings: `cargo run --release -p waveglider-env --example step_ids --
//! WaveGlider-v1 64 200` (the tethered glider's ids too: `WaveGliderTethered-v0`).

use waveglider_env::batch::{AutoresetMode, Batch};
use waveglider_env::env::ResetOptions;
use waveglider_env::tasks::ENV_IDS;
use waveglider_env::tasks::Registered;
use waveglider_env::tethered::TETHERED_IDS;
use waveglider_sim::vehicle::tethered::TetheredSimulator;

fn run<B: Registered>(batch: &mut Batch<B>, steps: usize) {
    let n = batch.len();
    batch
        .reset(Some(0), &ResetOptions::default(), None)
        .unwrap();
    let a = batch.action_dim();
    let actions: Vec<f32> = (0..n * a)
        .map(|i| ((i * 37 % 101) as f32 / 50.0) - 1.0)
        .collect();
    for _ in 0..steps {
        batch.step(&actions).unwrap();
    }
    println!("{}", batch.observations()[0]);
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: step_ids ID NUM_ENVS STEPS";
    let name = args.get(1).expect(usage);
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).expect(usage);
    let steps: usize = args.get(3).and_then(|s| s.parse().ok()).expect(usage);
    if let Some(id) = ENV_IDS.iter().find(|e| e.id == name) {
        let mut batch = Batch::new(id.defaults(), n, 1, AutoresetMode::NextStep).unwrap();
        run(&mut batch, steps);
    } else {
        let id = TETHERED_IDS
            .iter()
            .find(|e| e.id == name)
            .expect("a registered id");
        let mut batch =
            Batch::<TetheredSimulator>::build(id.defaults(), n, 1, AutoresetMode::NextStep)
                .unwrap();
        run(&mut batch, steps);
    }
}
