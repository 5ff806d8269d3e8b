//! Runs the nominal case for N physics steps (default 20 000), for profilers:
//! `valgrind --tool=callgrind target/release/examples/profile_step 2000` counts instructions
//! per RK4 step (divide the total by the steps); `perf record` works the same way. A second
//! argument, a TOML document, overrides the config, e.g. the nominal sea's energy as a
//! 32-component short-crested JONSWAP sea with a current:
//! `profile_step 2000 "$(printf '[sea]\nkind="jonswap"\nsignificant_height_m=0.7071\npeak_period_s=2.5133\nspreading_s=10.0\n[current]\nspeed_m_s=0.2\ndirection_deg=60.0')"`.

use waveglider_sim::{Config, DEFAULT_DT, Simulator};

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("a step count"))
        .unwrap_or(20_000);
    let config = match std::env::args().nth(2) {
        Some(text) => Config::from_toml_str(&text).expect("a valid TOML config"),
        None => Config::default(),
    };
    let mut sim = Simulator::new(config, DEFAULT_DT).expect("a valid config");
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
