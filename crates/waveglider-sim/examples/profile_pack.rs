//! Steps four copies of a case N physics steps (default 2 000) on one kernel, for timings and
//! instruction counts: `valgrind --tool=callgrind target/release/examples/profile_pack 2000
//! avx2` (or `portable`, or `scalar` for the four envs one by one). Divide the total by 4 N
//! for the instructions per physics step per env. A third argument picks the sea: `regular`
//! (the nominal case, default), `spectral` (the nominal sea's energy as a 32-component
//! short-crested JONSWAP sea with a current, summed directly) or `incremental` (the same sea
//! summed incrementally); the four copies differ in their seed. Prints µs per physics step
//! per env.

use waveglider_sim::params::{CurrentParams, SeaKind, Spreading, Summation};
use waveglider_sim::simd::kernel::{self, Isa};
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("a step count"))
        .unwrap_or(2_000);
    let kernel_name = std::env::args().nth(2).unwrap_or_else(|| "avx2".into());
    let sea = std::env::args().nth(3).unwrap_or_else(|| "regular".into());
    let mut sims: Vec<Simulator> = (0..4)
        .map(|l| {
            let mut config = Config::default();
            if sea != "regular" {
                config.sea.kind = SeaKind::Jonswap;
                // H_s = 4 √(A²/2) for the nominal A = 0.25 m: 1/√2.
                config.sea.significant_height_m = std::f64::consts::FRAC_1_SQRT_2;
                config.sea.peak_period_s = 2.5133;
                config.sea.spreading_s = Spreading::CosTwoS(10.0);
                config.sea.seed = l;
                config.current = CurrentParams {
                    speed_m_s: 0.2,
                    direction_deg: 60.0,
                };
                config.sea.summation = match sea.as_str() {
                    "spectral" => Summation::Direct,
                    "incremental" => Summation::Incremental,
                    other => panic!("unknown sea {other}"),
                };
            }
            Simulator::new(config, DEFAULT_DT).expect("a valid config")
        })
        .collect();
    let start = std::time::Instant::now();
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
    let micros = start.elapsed().as_secs_f64() * 1e6 / (4 * steps) as f64;
    println!(
        "x = {:.6} m after {steps} steps; {micros:.3} µs per physics step per env",
        sims[3].state().position.x
    );
}
