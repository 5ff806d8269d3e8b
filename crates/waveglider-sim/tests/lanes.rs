//! The lane kernel is the scalar path in every lane, bit for bit: random configurations
//! (perturbed models, regular and spectral seas in any direction, currents, rudder and fin,
//! the strip buoyancy model), random commands, random step counts, lanes that diverge or sit
//! empty, on every instruction set this CPU has. Run in release mode.

use proptest::prelude::*;
use waveglider_sim::model::Perturbation;
use waveglider_sim::params::{BuoyancyModel, CurrentParams, IntegratorMethod, SeaKind, Spreading};
use waveglider_sim::sim::Command;
use waveglider_sim::simd::kernel::{self, Isa};
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

/// One lane's draw: the sea, the current, the perturbation and the command.
#[derive(Debug, Clone)]
struct LaneDraw {
    spectral: u8,
    amplitude: f64,
    frequency: f64,
    direction: f64,
    seed: u64,
    current: f64,
    current_direction: f64,
    perturbation: [f64; 6],
    limits: [f64; 2],
    thrust: f64,
    rudder: f64,
    start_x: f64,
}

fn lane_draw() -> impl Strategy<Value = LaneDraw> {
    (
        (
            0u8..3,
            0.0..0.6f64,
            1.0..3.5f64,
            -180.0..180.0f64,
            0u64..1000,
        ),
        (0.0..0.8f64, -180.0..180.0f64),
        prop::array::uniform6(0.7..1.3f64),
        (
            0.0..1.2f64,
            0.0..1.2f64,
            0.0..1.0f64,
            -1.0..1.0f64,
            -50.0..50.0f64,
        ),
    )
        .prop_map(
            |((spectral, amplitude, frequency, direction, seed), (current, cd), p, c)| LaneDraw {
                spectral,
                amplitude,
                frequency,
                direction,
                seed,
                current,
                current_direction: cd,
                perturbation: p,
                limits: [c.0, c.1],
                thrust: c.2,
                rudder: c.3,
                start_x: c.4,
            },
        )
}

/// The shared structure of a pack: which vertical foils, which buoyancy model.
#[derive(Debug, Clone, Copy)]
struct Shape {
    rudder: bool,
    fin: bool,
    strip: bool,
}

fn shape() -> impl Strategy<Value = Shape> {
    (any::<bool>(), any::<bool>(), prop::bool::weighted(0.2))
        .prop_map(|(rudder, fin, strip)| Shape { rudder, fin, strip })
}

fn simulator(shape: Shape, d: &LaneDraw) -> Simulator {
    simulator_with(shape, d, None)
}

/// [`simulator`], or with `split = Some(f)` on `rk4-split` at the fraction f of the largest
/// physics step it accepts (each lane its own step and stop substeps).
fn simulator_with(shape: Shape, d: &LaneDraw, split: Option<f64>) -> Simulator {
    let mut c = Config::calibrated();
    c.rudder.enabled = shape.rudder;
    c.fin.enabled = shape.fin;
    if shape.strip {
        c.hull.buoyancy_model = BuoyancyModel::Strip;
    }
    c.sea.kind = match d.spectral {
        0 => SeaKind::Regular,
        1 => SeaKind::Jonswap,
        _ => SeaKind::PiersonMoskowitz,
    };
    c.sea.amplitude_m = d.amplitude;
    c.sea.frequency_rad_s = d.frequency;
    c.sea.direction_deg = if d.spectral == 0 && d.seed % 3 == 0 {
        0.0
    } else {
        d.direction
    };
    c.sea.seed = d.seed;
    c.sea.significant_height_m = 2.0 * d.amplitude + 0.1;
    c.sea.peak_period_s = 3.0 + d.frequency;
    if d.seed % 2 == 0 {
        c.sea.spreading_s = Spreading::CosTwoS(2.0 + d.frequency);
    }
    c.current = CurrentParams {
        speed_m_s: if d.seed % 4 == 1 { 0.0 } else { d.current },
        direction_deg: d.current_direction,
    };
    let dt = match split {
        None => DEFAULT_DT,
        Some(fraction) => {
            c.integrator.method = IntegratorMethod::Rk4Split;
            fraction * Simulator::largest_dt(&c).expect("a valid configuration")
        }
    };
    let mut sim = Simulator::new(c, dt).expect("a valid configuration");
    sim.perturb(&Perturbation::from_array(d.perturbation))
        .expect("a valid perturbation");
    let model = sim.model();
    let max_limit = model.physics.joint.limit_max;
    let max_thrust = model.physics.propeller.max_thrust;
    let max_rudder = model.physics.rudder.max_deflection;
    let mut state = *sim.state();
    state.position.x = d.start_x;
    sim.set_state(state).unwrap();
    sim.set_command(Command {
        limits: [d.limits[0].min(max_limit), d.limits[1].min(max_limit)],
        thrust: d.thrust * max_thrust,
        rudder: d.rudder * max_rudder,
    })
    .unwrap();
    sim
}

fn bits(sim: &Simulator) -> Vec<u64> {
    sim.state().to_array().iter().map(|v| v.to_bits()).collect()
}

/// Steps `lanes` (None: an empty lane) on `isa` for `n` steps, twice in a row, and each lane
/// alone on the scalar path; every lane must match bit for bit, results included.
fn check_pack(isa: Isa, lanes: &[Option<Simulator>; 4], n: usize) {
    let mut packed: [Option<Simulator>; 4] = lanes.clone();
    let mut scalar: [Option<Simulator>; 4] = lanes.clone();
    for _ in 0..2 {
        let mut refs = packed.each_mut().map(|s| s.as_mut());
        let results = kernel::step_pack_on(isa, &mut refs, n).expect("available");
        for l in 0..4 {
            let expected = scalar[l].as_mut().map(|s| s.step(n));
            assert_eq!(results[l], expected, "{isa:?} lane {l} result");
            if let (Some(p), Some(s)) = (&packed[l], &scalar[l]) {
                assert_eq!(bits(p), bits(s), "{isa:?} lane {l} state");
            }
        }
    }
}

fn isas() -> Vec<Isa> {
    [Isa::Portable, Isa::Avx2]
        .into_iter()
        .filter(|i| i.available())
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn every_lane_is_its_scalar_env_bit_for_bit(
        shape in shape(),
        draws in prop::array::uniform4(lane_draw()),
        empty in prop::array::uniform4(prop::bool::weighted(0.15)),
        n in 1usize..60,
    ) {
        let lanes: [Option<Simulator>; 4] = std::array::from_fn(|l| {
            (!empty[l]).then(|| simulator(shape, &draws[l]))
        });
        for isa in isas() {
            check_pack(isa, &lanes, n);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// The same for `rk4-split`, each lane at its own physics step (and so its own number of
    /// stop substeps).
    #[test]
    fn every_rk4_split_lane_is_its_scalar_env_bit_for_bit(
        shape in shape(),
        draws in prop::array::uniform4(lane_draw()),
        fractions in prop::array::uniform4(0.05..0.7f64),
        empty in prop::array::uniform4(prop::bool::weighted(0.15)),
        n in 1usize..40,
    ) {
        let lanes: [Option<Simulator>; 4] = std::array::from_fn(|l| {
            (!empty[l]).then(|| simulator_with(shape, &draws[l], Some(fractions[l])))
        });
        for isa in isas() {
            check_pack(isa, &lanes, n);
        }
    }
}

/// A pack of one RK4 and three `rk4-split` simulators is stepped one by one, each on its
/// own integrator, as alone; the three `rk4-split` ones, each at its own step and number of
/// stop substeps, share a pack.
#[test]
fn integrators_do_not_share_a_pack() {
    let draw = LaneDraw {
        spectral: 1,
        amplitude: 0.3,
        frequency: 2.5,
        direction: 30.0,
        seed: 3,
        current: 0.2,
        current_direction: 0.0,
        perturbation: [1.0; 6],
        limits: [0.3, 0.2],
        thrust: 0.5,
        rudder: 0.0,
        start_x: 0.0,
    };
    let shape = Shape {
        rudder: false,
        fin: false,
        strip: false,
    };
    let split = [0.1, 0.5, 0.7].map(|f| simulator_with(shape, &draw, Some(f)));
    // Each its own number of stop substeps.
    assert_eq!(split.each_ref().map(|s| s.stop_substeps()), [1, 2, 3]);
    let rk4 = simulator(shape, &draw);
    assert!(!rk4.packable_with(&split[0]) && split[0].packable_with(&split[2]));
    let [a, b, c] = split;
    let lanes = [Some(rk4), Some(a.clone()), Some(b.clone()), Some(c.clone())];
    for isa in isas() {
        check_pack(isa, &lanes, 300);
    }
    // Three rk4-split lanes at their own steps and substeps share one pack.
    let lanes = [Some(a), None, Some(b), Some(c)];
    for isa in isas() {
        check_pack(isa, &lanes, 300);
    }
}

/// A lane pushed out of the envelope stops at its last accepted state with the scalar
/// path's error and time, while the other lanes go on.
#[test]
fn a_diverging_lane_stops_alone() {
    let draw = LaneDraw {
        spectral: 0,
        amplitude: 0.3,
        frequency: 2.5,
        direction: 0.0,
        seed: 3,
        current: 0.0,
        current_direction: 0.0,
        perturbation: [1.0; 6],
        limits: [0.3, 0.3],
        thrust: 0.0,
        rudder: 0.0,
        start_x: 0.0,
    };
    let shape = Shape {
        rudder: false,
        fin: false,
        strip: false,
    };
    let mut lanes: [Option<Simulator>; 4] = std::array::from_fn(|_| Some(simulator(shape, &draw)));
    // Lane 2: a hull set moving faster than the envelope allows (a caller's state is only
    // checked for finiteness here): its first step is refused.
    let sim = lanes[2].as_mut().unwrap();
    let mut s = *sim.state();
    s.twist[0] = 12.0;
    sim.set_state(s).unwrap();
    let mut alone = lanes[2].clone().unwrap();
    let expected = alone.step(200);
    assert!(
        expected.is_err(),
        "the lane must diverge for the test to mean anything"
    );
    for isa in isas() {
        check_pack(isa, &lanes, 200);
    }
}

/// The packed kernel with every lane identical equals the scalar path (the default model,
/// the paper's regular wave): the common case, stated plainly.
#[test]
fn four_copies_of_the_default_env_match_it() {
    let sim = Simulator::new(Config::calibrated(), DEFAULT_DT).unwrap();
    let lanes = [
        Some(sim.clone()),
        Some(sim.clone()),
        Some(sim.clone()),
        None,
    ];
    for isa in isas() {
        check_pack(isa, &lanes, 500);
    }
    assert!(kernel::selected().available());
}
