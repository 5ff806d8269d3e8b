//! The tethered glider's lane kernel is its scalar step in every lane, bit for bit: random
//! seas (regular and spectral, any direction, different component counts), currents,
//! start poses and times (the exact sin/cos of the sea's large phases), commands and step
//! counts, lanes that sit empty or are pushed to diverge, and gliders that cannot share a
//! pack (the water read at every point, other parameters), on every instruction set this CPU
//! has. Run in release mode.

use proptest::prelude::*;
use waveglider_sim::params::{CurrentParams, SeaKind, SeaParams};
use waveglider_sim::sim::Command;
use waveglider_sim::simd::kernel::{self, Isa};
use waveglider_sim::vehicle::tethered::{TetheredParams, TetheredSimulator, WaterSampling};

/// One lane's draw.
#[derive(Debug, Clone)]
struct LaneDraw {
    kind: u8,
    height: f64,
    period: f64,
    components: usize,
    direction: f64,
    seed: u64,
    current: f64,
    current_direction: f64,
    start: [f64; 3],
    late: bool,
    command: [f64; 4],
    kick: bool,
}

fn lane_draw() -> impl Strategy<Value = LaneDraw> {
    (
        (
            0u8..3,
            0.2..2.5f64,
            5.0..11.0f64,
            prop::sample::select(vec![1usize, 7, 16, 30, 32, 45]),
            -180.0..180.0f64,
            0u64..1000,
        ),
        (0.0..0.6f64, -180.0..180.0f64),
        (prop::array::uniform3(-40.0..40.0f64), any::<bool>()),
        (
            prop::array::uniform4(0.0..1.0f64),
            prop::bool::weighted(0.1),
        ),
    )
        .prop_map(
            |(
                (kind, height, period, components, direction, seed),
                (current, cd),
                (start, late),
                (command, kick),
            )| {
                LaneDraw {
                    kind,
                    height,
                    period,
                    components,
                    direction,
                    seed,
                    current,
                    current_direction: cd,
                    start,
                    late,
                    command,
                    kick,
                }
            },
        )
}

fn glider(d: &LaneDraw, water: WaterSampling, params: TetheredParams) -> TetheredSimulator {
    let sea = SeaParams {
        kind: [
            SeaKind::Regular,
            SeaKind::Jonswap,
            SeaKind::PiersonMoskowitz,
        ][d.kind as usize],
        amplitude_m: 0.5 * d.height.min(1.0),
        frequency_rad_s: 2.0 * std::f64::consts::PI / d.period,
        significant_height_m: d.height,
        peak_period_s: d.period,
        components: d.components,
        direction_deg: d.direction,
        seed: d.seed,
        ..SeaParams::default()
    };
    let current = CurrentParams {
        speed_m_s: d.current,
        direction_deg: d.current_direction,
    };
    let mut sim = TetheredSimulator::new(params, sea, current, 0.01).unwrap();
    sim.set_water(water).unwrap();
    sim.start(
        [d.start[0], d.start[1]],
        0.0,
        [0.0, 0.0, d.start[2] / 20.0],
        [0.1, -0.1],
    )
    .unwrap();
    let mut state = sim.state();
    if d.late {
        // Far enough into a run (ω t above 2¹⁹ π/2 for every spectral sea drawn: ω_max is at
        // least the peak's 0.57 rad/s) that its largest phases take the exact sin/cos.
        state.time = 5.0e6 + d.start[0];
    }
    if d.kick {
        // Toward the envelope: some of these steps are refused.
        state.y[waveglider_sim::vehicle::tethered::physics::SUB_VELOCITY] = 14.9;
    }
    sim.set_state(state).unwrap();
    let p = sim.physics().params;
    let c = d.command;
    sim.set_command(Command {
        limits: [c[0] * p.wing_limit_max, c[1] * p.wing_limit_max],
        thrust: c[2] * p.thrust_max,
        rudder: (2.0 * c[3] - 1.0) * p.rudder_max,
    })
    .unwrap();
    sim
}

/// Every bit of a glider's state, and its step's result.
fn bits(sim: &TetheredSimulator, r: &Result<(), waveglider_sim::SimError>) -> (Vec<u64>, String) {
    let s = sim.state();
    let mut v: Vec<u64> = s.y.iter().map(|x| x.to_bits()).collect();
    v.extend([s.time, s.limits[0], s.limits[1], s.rudder].map(f64::to_bits));
    (v, format!("{r:?}"))
}

fn check(draws: &[LaneDraw; 4], present: [bool; 4], odd: Option<usize>, steps: usize) {
    let make = |l: usize| {
        let (water, mut params) = (WaterSampling::Local, TetheredParams::sv3());
        match odd {
            Some(0) if l == 1 => return glider(&draws[l], WaterSampling::Points, params),
            Some(1) if l == 2 => params.tether_length += 0.5,
            _ => {}
        }
        glider(&draws[l], water, params)
    };
    let reference: Vec<Option<(Vec<u64>, String)>> = (0..4)
        .map(|l| {
            present[l].then(|| {
                let mut sim = make(l);
                let r = sim.step(steps);
                bits(&sim, &r)
            })
        })
        .collect();
    for isa in [Isa::Portable, Isa::Avx2] {
        if !isa.available() {
            continue;
        }
        let mut sims: Vec<TetheredSimulator> = (0..4).map(make).collect();
        let mut refs: Vec<Option<&mut TetheredSimulator>> = sims
            .iter_mut()
            .zip(present)
            .map(|(s, p)| p.then_some(s))
            .collect();
        let mut pack: [Option<&mut TetheredSimulator>; 4] = std::array::from_fn(|l| refs[l].take());
        let results = kernel::step_tethered_pack_on(isa, &mut pack, steps).unwrap();
        for l in 0..4 {
            let got = match (&pack[l], &results[l]) {
                (Some(sim), Some(r)) => Some(bits(sim, r)),
                (None, None) => None,
                _ => panic!("lane {l}: a result for an empty lane or none for a glider"),
            };
            assert_eq!(got, reference[l], "{} lane {l}", isa.name());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Four gliders (or fewer) in one pack step as each alone.
    #[test]
    fn every_lane_is_its_scalar_glider(
        draws in prop::array::uniform4(lane_draw()),
        present in prop::array::uniform4(prop::bool::weighted(0.85)),
        steps in 1usize..40,
    ) {
        check(&draws, present, None, steps);
    }

    /// A glider that reads the water at every point, or has other parameters, does not share
    /// a pack; the others step as each alone.
    #[test]
    fn gliders_that_cannot_share_a_pack_step_one_by_one(
        draws in prop::array::uniform4(lane_draw()),
        odd in 0usize..2,
        steps in 1usize..20,
    ) {
        check(&draws, [true; 4], Some(odd), steps);
    }
}

/// A lane whose step is refused keeps its last accepted state and stops with the error its
/// scalar glider gives, while the others go on.
#[test]
fn a_diverging_lane_stops_alone() {
    let draw = |seed: u64, kick: bool| LaneDraw {
        kind: 1,
        height: 1.5,
        period: 7.0,
        components: 32,
        direction: 30.0,
        seed,
        current: 0.2,
        current_direction: 10.0,
        start: [1.0, -2.0, 0.3],
        late: false,
        command: [0.5, 0.4, 0.3, 0.6],
        kick,
    };
    let draws = [
        draw(1, false),
        draw(2, true),
        draw(3, false),
        draw(4, false),
    ];
    let mut alone = glider(&draws[1], WaterSampling::Local, TetheredParams::sv3());
    assert!(alone.step(50).is_err(), "the kicked glider diverges");
    check(&draws, [true; 4], None, 50);
}
