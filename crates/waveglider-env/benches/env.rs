//! Criterion benches of the task: one control step of a single env (125 physics steps of 2 ms
//! at the defaults), and a batch step at N = 1, 64, 256, 1024 on 1 and 2 threads, on the
//! scalar and the lane kernel (`batch_step/{scalar,auto}_n64_threads1`, ...).
//!
//! `cargo bench -p waveglider-env --bench env`. Seeded inputs; setup outside the timed region.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use waveglider_env::EnvConfig;
use waveglider_env::batch::{AutoresetMode, Batch, Kernel};
use waveglider_env::env::{Env, ResetOptions};
use waveglider_env::observation::OBS_DIM;

fn actions(n: usize) -> Vec<f32> {
    (0..n * 3)
        .map(|i| ((i * 37 % 101) as f32 / 50.0) - 1.0)
        .collect()
}

fn control_step(c: &mut Criterion) {
    let mut env = Env::new(Arc::new(EnvConfig::default())).unwrap();
    let mut obs = [0.0f32; OBS_DIM];
    env.reset(Some(0), &ResetOptions::default(), &mut obs)
        .unwrap();
    let a = [-0.4f32, -0.3, 0.0];
    c.bench_function("env_control_step", |b| {
        b.iter_batched_ref(
            || env.clone(),
            |e| e.step(black_box(&a), &mut obs).unwrap(),
            BatchSize::SmallInput,
        )
    });
}

fn batch_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("batch_step");
    group.sample_size(10);
    for n in [1usize, 64, 256, 1024] {
        for threads in [1usize, 2] {
            for kernel in [Kernel::Scalar, Kernel::Auto] {
                let mut batch =
                    Batch::new(EnvConfig::default(), n, threads, AutoresetMode::NextStep).unwrap();
                batch.set_kernel(kernel);
                batch
                    .reset(Some(0), &ResetOptions::default(), None)
                    .unwrap();
                let a = actions(n);
                group.throughput(Throughput::Elements(n as u64));
                let name = format!("{}_n{n}_threads{threads}", kernel.name());
                group.bench_function(name, |b| b.iter(|| batch.step(black_box(&a)).unwrap()));
            }
        }
    }
    group.finish();
}

criterion_group!(benches, control_step, batch_step);
criterion_main!(benches);
