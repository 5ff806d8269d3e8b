//! Criterion benches of the physics step and its parts.
//!
//! `cargo bench -p waveglider-sim --bench step`. Inputs are fixed (the nominal case, 5 s in,
//! so wings are moving and the hull is awash); setup is outside the timed region.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use waveglider_sim::dynamics::{forward, mass_matrix, rnea};
use waveglider_sim::kinematics::Kinematics;
use waveglider_sim::loads::{self, Actuation};
use waveglider_sim::params::{SeaKind, Spreading};
use waveglider_sim::sim::{DynamicsPath, velocity_of};
use waveglider_sim::simd::kernel::{self, Isa};
use waveglider_sim::{Config, DEFAULT_DT, Simulator};

fn warmed_up_in(config: Config) -> Simulator {
    let mut sim = Simulator::new(config, DEFAULT_DT).unwrap();
    sim.step(5000).unwrap();
    sim
}

fn warmed_up() -> Simulator {
    warmed_up_in(Config::default())
}

/// The nominal sea's energy as a short-crested JONSWAP sea of 32 components with a current.
fn irregular() -> Config {
    let mut c = Config::default();
    c.sea.kind = SeaKind::Jonswap;
    c.sea.significant_height_m = 4.0 * 0.25 / 2f64.sqrt();
    c.sea.peak_period_s = 2.0 * std::f64::consts::PI / 2.5;
    c.sea.components = 32;
    c.sea.spreading_s = Spreading::CosTwoS(10.0);
    c.current.speed_m_s = 0.2;
    c.current.direction_deg = 60.0;
    c
}

/// 20 physics steps (one env step of the default task) for four envs: one by one on the scalar
/// path, and as one pack on each instruction set this CPU has. Divide by 80 for the time per
/// physics step per env.
fn pack_benches(c: &mut Criterion) {
    for (name, config) in [("regular", Config::default()), ("jonswap_32", irregular())] {
        let sim = warmed_up_in(config);
        let four: Vec<Simulator> = (0..4).map(|_| sim.clone()).collect();
        c.bench_function(&format!("four_envs_20_steps_{name}_scalar"), |b| {
            b.iter_batched_ref(
                || four.clone(),
                |sims| {
                    for s in sims.iter_mut() {
                        s.step(20).unwrap();
                    }
                },
                BatchSize::SmallInput,
            )
        });
        for isa in [Isa::Portable, Isa::Avx2] {
            if !isa.available() {
                continue;
            }
            c.bench_function(&format!("four_envs_20_steps_{name}_{}", isa.name()), |b| {
                b.iter_batched_ref(
                    || four.clone(),
                    |sims| {
                        let mut refs: [Option<&mut Simulator>; 4] = {
                            let mut it = sims.iter_mut();
                            std::array::from_fn(|_| it.next())
                        };
                        black_box(kernel::step_pack_on(isa, &mut refs, 20));
                    },
                    BatchSize::SmallInput,
                )
            });
        }
    }
}

fn benches(c: &mut Criterion) {
    pack_benches(c);
    let sim = warmed_up();
    c.bench_function("rk4_step_full_model", |b| {
        b.iter_batched_ref(
            || sim.clone(),
            |s| s.step(1).unwrap(),
            BatchSize::SmallInput,
        )
    });
    let irregular = warmed_up_in(irregular());
    c.bench_function("rk4_step_jonswap_32_directional_current", |b| {
        b.iter_batched_ref(
            || irregular.clone(),
            |s| s.step(1).unwrap(),
            BatchSize::SmallInput,
        )
    });
    let mut reference = sim.clone();
    reference.set_dynamics_path(DynamicsPath::Algorithm1);
    c.bench_function("rk4_step_algorithm1_reference", |b| {
        b.iter_batched_ref(
            || reference.clone(),
            |s| s.step(1).unwrap(),
            BatchSize::SmallInput,
        )
    });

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
    c.bench_function("kinematics", |b| {
        b.iter(|| {
            Kinematics::new(
                &model.physics,
                black_box(&s.position),
                &s.attitude,
                &s.joints,
            )
        })
    });
    c.bench_function("loads_all", |b| {
        b.iter(|| {
            loads::compute(
                &model.physics,
                sim.sea(),
                black_box(&kin),
                &vel,
                &act,
                s.time,
                true,
            )
        })
    });
    c.bench_function("hydrostatics_closed_form", |b| {
        b.iter(|| {
            waveglider_sim::hull::ellipsoid_below_plane(
                &model.physics.hull.semi_axes,
                black_box(&kin.down_in_body()),
                0.1,
            )
        })
    });
    let l = loads::compute(&model.physics, sim.sea(), &kin, &vel, &act, s.time, true);
    let relative = nalgebra::Vector3::new(-0.4, 0.05, 0.3);
    c.bench_function("wing_foil_force", |b| {
        b.iter(|| {
            model.physics.foil.force(
                black_box(&relative),
                model.physics.wings[0].area,
                model.physics.density,
            )
        })
    });
    c.bench_function("inverse_dynamics_rnea", |b| {
        b.iter(|| forward::bias(model, black_box(&kin), &vel, &l))
    });
    c.bench_function("mass_matrix_structured_solve", |b| {
        b.iter(|| mass_matrix::solve(model, black_box(&kin), &vel))
    });
    c.bench_function("mass_matrix_composite_dense", |b| {
        b.iter(|| mass_matrix::composite(model, black_box(&kin)).to_dense())
    });
    c.bench_function("mass_matrix_algorithm1", |b| {
        b.iter(|| mass_matrix::algorithm1(model, sim.sea(), black_box(&kin), &act, s.time))
    });
    let zero = waveglider_sim::loads::Generalized::zeros();
    c.bench_function("rnea_no_loads", |b| {
        b.iter(|| rnea::inverse_dynamics(model, black_box(&kin), &vel, &zero, None))
    });
}

criterion_group!(step, benches);
criterion_main!(step);
