//! The incremental spectral sum (`sea.summation = "incremental"`) in the lane kernel: every
//! lane bitwise its scalar env, for packs mixing incremental, direct and regular seas and
//! different component counts, through resets; and the default stays the direct sum.

use waveglider_sim::params::{CurrentParams, SeaKind, Spreading, Summation};
use waveglider_sim::sim::Command;
use waveglider_sim::simd::kernel::{self, Isa};
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

fn sim(kind: SeaKind, summation: Summation, components: usize, seed: u64) -> Simulator {
    let mut c = Config::stabilised();
    c.sea.kind = kind;
    c.sea.summation = summation;
    c.sea.components = components;
    c.sea.seed = seed;
    c.sea.significant_height_m = 0.7;
    c.sea.peak_period_s = 2.5 + 0.1 * seed as f64;
    c.sea.spreading_s = Spreading::CosTwoS(10.0);
    c.current = CurrentParams {
        speed_m_s: 0.2,
        direction_deg: 60.0,
    };
    let mut s = Simulator::new(c, DEFAULT_DT).unwrap();
    let limit = s.model().physics.joint.limit;
    s.set_command(Command {
        limits: [limit; 2],
        thrust: 1.5,
        rudder: 0.05 * seed as f64,
    })
    .unwrap();
    s
}

fn bits(sim: &Simulator) -> Vec<u64> {
    sim.state().to_array().iter().map(|v| v.to_bits()).collect()
}

#[test]
fn every_lane_is_its_scalar_env_in_incremental_mode() {
    let inc = Summation::Incremental;
    let packs = [
        [
            sim(SeaKind::Jonswap, inc, 32, 1),
            sim(SeaKind::Jonswap, inc, 32, 2),
            sim(SeaKind::PiersonMoskowitz, inc, 32, 3),
            sim(SeaKind::Jonswap, inc, 32, 4),
        ],
        [
            sim(SeaKind::Jonswap, inc, 32, 1),
            sim(SeaKind::Jonswap, inc, 7, 2),
            sim(SeaKind::Jonswap, Summation::Direct, 20, 3),
            sim(SeaKind::Regular, inc, 32, 4),
        ],
    ];
    for isa in [Isa::Portable, Isa::Avx2]
        .into_iter()
        .filter(|i| i.available())
    {
        for lanes in &packs {
            let mut packed: Vec<Simulator> = lanes.to_vec();
            let mut scalar: Vec<Simulator> = lanes.to_vec();
            for round in 0..6 {
                if round == 3 {
                    // A reset in the middle: the trackers start over in both.
                    for s in packed.iter_mut().chain(scalar.iter_mut()) {
                        let state = *s.state();
                        s.reset(state).unwrap();
                    }
                }
                let mut it = packed.iter_mut();
                let mut refs: [Option<&mut Simulator>; 4] = std::array::from_fn(|_| it.next());
                let results = kernel::step_pack_on(isa, &mut refs, 150).unwrap();
                for l in 0..4 {
                    assert_eq!(results[l], Some(scalar[l].step(150)), "{isa:?} lane {l}");
                    assert_eq!(bits(&packed[l]), bits(&scalar[l]), "{isa:?} lane {l}");
                }
            }
        }
    }
}

#[test]
fn incremental_stays_close_to_direct_and_default_is_direct() {
    assert_eq!(Config::default().sea.summation, Summation::Direct);
    let mut inc = sim(SeaKind::Jonswap, Summation::Incremental, 32, 1);
    let mut direct = sim(SeaKind::Jonswap, Summation::Direct, 32, 1);
    inc.step(2_000).unwrap();
    direct.step(2_000).unwrap();
    let (a, b) = (inc.state(), direct.state());
    assert_ne!(bits(&inc), bits(&direct));
    assert!(
        (a.position - b.position).norm() < 1e-8,
        "{:?}",
        a.position - b.position
    );
}
