//! Runs one part of the derivative evaluation N times at a fixed mid-run state, for
//! instruction counts: `valgrind --tool=callgrind target/release/examples/profile_parts loads
//! 2000` minus the same with 1000, divided by 1000, is the part's instructions per call.
//! Parts: kinematics, loads, bias, mass_matrix (dense composite), solve (the structured
//! M a = b), ldlt (the 5×5 solve alone), step (one RK4 step of a fresh clone, clone included).
//! The inputs are fixed, so the optimiser may hoist some work out of the loop: these are lower
//! bounds. For the costs inside a real step, mark the part `#[inline(never)]` and read the
//! inclusive counts of `profile_step` in `callgrind_annotate --inclusive=yes`.

use std::hint::black_box;

use waveglider_sim::dynamics::ldlt::{Matrix5, Vector5, solve_spd5};
use waveglider_sim::dynamics::{forward, mass_matrix};
use waveglider_sim::kinematics::Kinematics;
use waveglider_sim::loads::{self, Actuation};
use waveglider_sim::sim::velocity_of;
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

fn main() {
    let mut args = std::env::args().skip(1);
    let part = args.next().expect("a part name");
    let n: usize = args.next().map_or(1000, |s| s.parse().expect("a count"));
    let mut sim = Simulator::new(Config::default(), DEFAULT_DT).expect("default config");
    sim.step(5000).expect("finite");
    let model = sim.model();
    let s = *sim.state();
    let kin = Kinematics::new(&model.physics, &s.position, &s.attitude, &s.joints);
    let vel = velocity_of(&s);
    let act = Actuation {
        limits: s.limits,
        thrust: s.thrust,
        rudder: s.rudder,
        rudder_rate: 0.0,
    };
    let l = loads::compute(&model.physics, sim.sea(), &kin, &vel, &act, s.time, true);
    let mut sink = 0.0;
    for _ in 0..n {
        sink += match part.as_str() {
            "kinematics" => {
                Kinematics::new(
                    &model.physics,
                    black_box(&s.position),
                    &s.attitude,
                    &s.joints,
                )
                .rotation[(0, 0)]
            }
            "loads" => {
                loads::compute(
                    &model.physics,
                    sim.sea(),
                    black_box(&kin),
                    &vel,
                    &act,
                    s.time,
                    true,
                )
                .hull[0]
            }
            "bias" => forward::bias(model, black_box(&kin), &vel, &l)[0],
            "mass_matrix" => mass_matrix::composite(model, black_box(&kin)).hull[(0, 0)],
            "solve" => mass_matrix::solve(model, black_box(&kin), &vel).map_or(0.0, |a| a[0]),
            "step" => {
                let mut copy = sim.clone();
                copy.step(1).expect("finite");
                copy.state().position.x
            }
            "ldlt" => {
                let k = Matrix5::from_fn(|i, j| {
                    if i == j {
                        2.0
                    } else {
                        0.1 / (1.0 + (i + j) as f64)
                    }
                });
                solve_spd5(black_box(&k), &Vector5::repeat(1.0)).map_or(0.0, |x| x[0])
            }
            other => panic!("unknown part {other}"),
        };
    }
    println!("{part} x {n}: {sink:e}");
}
