//! Runs the nominal case for N physics steps (default 20 000), for profilers:
//! `valgrind --tool=callgrind target/release/examples/profile_step 2000` counts instructions
//! per RK4 step (divide the total by the steps); `perf record` works the same way.

use waveglider_sim::{Config, DEFAULT_DT, Simulator};

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("a step count"))
        .unwrap_or(20_000);
    let mut sim = Simulator::new(Config::default(), DEFAULT_DT).expect("default config");
    sim.step(steps).expect("finite");
    let bits: u64 = sim
        .state()
        .to_array()
        .iter()
        .fold(0, |h, v| h.rotate_left(7) ^ v.to_bits());
    println!(
        "x = {:.6} m after {steps} steps (state hash {bits:016x})",
        sim.state().position.x
    );
}
