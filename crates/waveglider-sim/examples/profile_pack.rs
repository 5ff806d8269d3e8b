//! Steps four copies of the nominal case N physics steps (default 2 000) on one kernel, for
//! instruction counts: `valgrind --tool=callgrind target/release/examples/profile_pack 2000
//! avx2` (or `portable`, or `scalar` for the four envs one by one). Divide the total by 4 N
//! for the instructions per physics step per env.

use waveglider_sim::simd::kernel::{self, Isa};
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("a step count"))
        .unwrap_or(2_000);
    let kernel_name = std::env::args().nth(2).unwrap_or_else(|| "avx2".into());
    let sim = Simulator::new(Config::default(), DEFAULT_DT).expect("a valid config");
    let mut sims: Vec<Simulator> = (0..4).map(|_| sim.clone()).collect();
    match kernel_name.as_str() {
        "scalar" => {
            for s in &mut sims {
                s.step(steps).expect("finite");
            }
        }
        name => {
            let isa = if name == "portable" {
                Isa::Portable
            } else {
                Isa::Avx2
            };
            let mut it = sims.iter_mut();
            let mut refs: [Option<&mut Simulator>; 4] = std::array::from_fn(|_| it.next());
            let results = kernel::step_pack_on(isa, &mut refs, steps).expect("available");
            assert!(results.iter().all(|r| matches!(r, Some(Ok(())))));
        }
    }
    println!(
        "x = {:.6} m after {steps} steps",
        sims[3].state().position.x
    );
}
