//! Every force on the vehicle that is not inertia: hydrostatics, hull damping and added-mass
//! Coriolis (relative velocity), foil lift and drag, joint friction, the stops, the propeller.
//!
//! These enter the Newton–Euler recursion as external wrenches (paper §IV). They depend on
//! position and velocity only, never on acceleration. Cost: three wave samples (the hull and
//! each wing), one closed-form hydrostatics, two foil evaluations.

use nalgebra::{Vector3, Vector6};

use crate::foil::FoilForce;
use crate::hull::{self, Hydrostatics};
use crate::kinematics::Kinematics;
use crate::model::{JOINT_AXIS, JointModel, Model, PropellerModel, VerticalFoilModel};
use crate::params::BuoyancyModel;
use crate::sea::Sea;
use crate::spatial::{ang, cross_force, join, lin};

/// Generalised velocity or acceleration: [ν (6, body), q̇₁, q̇₂].
pub type Generalized = nalgebra::SVector<f64, 8>;

/// The actuators' present values (not their commands).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuation {
    /// Stop angles L₁, L₂ (rad).
    pub limits: [f64; 2],
    /// Propeller thrust (N).
    pub thrust: f64,
    /// Rudder deflection δ (rad).
    pub rudder: f64,
    /// Rudder deflection rate over the step (rad/s), for the actuator's power.
    pub rudder_rate: f64,
}

/// The load on a vertical foil of the hull (rudder or fin).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VerticalFoilLoad {
    /// Force on the hull (N), body axes.
    pub force: Vector3<f64>,
    /// The foil law's lift, drag and angle of attack (in the foil's own axes).
    pub foil: FoilForce,
    /// Moment of the force about the stock, along z_B (N m): what the actuator holds.
    pub hinge_torque: f64,
}

/// External loads and the quantities they came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads {
    /// Wrench on the hull at the body origin, body axes, Fossen order.
    pub hull: Vector6<f64>,
    /// Wrench on each wing at its hinge, wing axes.
    pub wings: [Vector6<f64>; 2],
    /// Torque on each joint from friction and the stops (N m).
    pub joints: [f64; 2],
    /// Submerged volume and centre of buoyancy.
    pub hydrostatics: Hydrostatics,
    /// Wave height above the hull centre (m, NED).
    pub surface_height: f64,
    /// ν_r, hull twist relative to the water.
    pub relative_twist: Vector6<f64>,
    /// Foil forces of each wing.
    pub foils: [FoilForce; 2],
    /// Spatial velocity of each wing in its own axes (X_i ν + S q̇_i), reused by the
    /// inverse dynamics at the same velocity.
    pub wing_velocities: [Vector6<f64>; 2],
    /// Propeller electrical power (W).
    pub propeller_power: f64,
    /// The rudder's load (zero without a rudder).
    pub rudder: VerticalFoilLoad,
    /// The fin's load (zero without a fin).
    pub fin: VerticalFoilLoad,
    /// Rudder actuator electrical power |τ δ̇| / η (W).
    pub rudder_power: f64,
}

/// Spatial velocity of wing `i` in its own axes: X_i ν + S q̇_i.
#[inline]
pub fn wing_velocity(kin: &Kinematics, velocity: &Generalized, i: usize) -> Vector6<f64> {
    let twist = velocity.fixed_rows::<6>(0).into_owned();
    let mut v = kin.wings[i].motion_to_child(&twist);
    v[JOINT_AXIS] += velocity[6 + i];
    v
}

/// All external loads at the given configuration and velocity. With `gravity` false, weight
/// and buoyancy are left out (Algorithm 1's "g ← 0").
pub fn compute(
    model: &Model,
    sea: &Sea,
    kin: &Kinematics,
    velocity: &Generalized,
    actuation: &Actuation,
    time: f64,
    gravity: bool,
) -> Loads {
    let wave_at_hull = sea.sample(&kin.position, time);
    let down = kin.down_in_body();
    let hydrostatics = match model.hull.buoyancy_model {
        BuoyancyModel::Plane => hull::ellipsoid_below_plane(
            &model.hull.semi_axes,
            &down,
            wave_at_hull.height - kin.position.z,
        ),
        BuoyancyModel::Strip => hull::ellipsoid_strips(
            &model.hull.semi_axes,
            &kin.rotation,
            &kin.position,
            sea,
            time,
            model.hull.strip_slices,
        ),
    };
    let wet_fraction = (hydrostatics.volume / model.hull.dry_volume).clamp(0.0, 1.0);

    let twist = velocity.fixed_rows::<6>(0).into_owned();
    let current_body = kin.rotation.tr_mul(&wave_at_hull.velocity);
    let relative_twist = twist - join(&current_body, &Vector3::zeros());

    let mut hull_wrench = hull::damping(
        &model.hull.linear_damping,
        &model.hull.quadratic_damping,
        &relative_twist,
        wet_fraction,
    );
    let added_momentum = model.hull.added_mass.component_mul(&relative_twist);
    hull_wrench -= cross_force(&relative_twist, &added_momentum);
    if sea.current().is_flowing() {
        // M_A ν̇_c: the added mass reacts to the acceleration relative to the water, and a
        // constant inertial current turns in the body frame at ν̇_c = −ω × ν_c (sea/current.rs).
        let current_rate = -ang(&twist).cross(&kin.rotation.tr_mul(&sea.current().velocity));
        for k in 0..3 {
            hull_wrench[k] += model.hull.added_mass[k] * current_rate[k];
        }
    }
    if gravity {
        hull_wrench += weight_and_buoyancy(model, &down, &hydrostatics);
    }
    hull_wrench += propeller_wrench(&model.propeller, actuation.thrust);
    let mut rudder = VerticalFoilLoad::default();
    let mut rudder_power = 0.0;
    if model.rudder.enabled {
        let (wrench, load) = vertical_foil_load(
            model,
            sea,
            kin,
            &twist,
            &model.rudder,
            actuation.rudder,
            time,
        );
        hull_wrench += wrench;
        rudder_power = (load.hinge_torque * actuation.rudder_rate).abs() / model.rudder.efficiency;
        rudder = load;
    }
    let mut fin = VerticalFoilLoad::default();
    if model.fin.enabled {
        let (wrench, load) = vertical_foil_load(model, sea, kin, &twist, &model.fin, 0.0, time);
        hull_wrench += wrench;
        fin = load;
    }

    // Written out per wing rather than by `[0, 1].map(..)`, which the optimiser does not
    // flatten (it cost about 500 instructions per call).
    let wing_velocities = [
        wing_velocity(kin, velocity, 0),
        wing_velocity(kin, velocity, 1),
    ];
    let (wing_1, foil_1) = wing_load(model, sea, kin, &wing_velocities[0], 0, time);
    let (wing_2, foil_2) = wing_load(model, sea, kin, &wing_velocities[1], 1, time);
    let joint = |i: usize| {
        joint_torque(
            &model.joint,
            velocity[6 + i],
            actuation.limits[i],
            kin.joints[i],
        )
    };
    let (wings, foils, joints) = ([wing_1, wing_2], [foil_1, foil_2], [joint(0), joint(1)]);

    Loads {
        hull: hull_wrench,
        wings,
        joints,
        hydrostatics,
        surface_height: wave_at_hull.height,
        relative_twist,
        foils,
        wing_velocities,
        propeller_power: propeller_power(
            &model.propeller,
            actuation.thrust,
            relative_twist[0],
            model.density,
        ),
        rudder,
        fin,
        rudder_power,
    }
}

/// Weight m g at r_G and buoyancy ρ g V_sub at r_B, body axes.
#[inline]
fn weight_and_buoyancy(model: &Model, down: &Vector3<f64>, hydro: &Hydrostatics) -> Vector6<f64> {
    let weight = down * (model.hull.mass * model.gravity);
    let buoyancy = -down * (model.density * model.gravity * hydro.volume);
    join(
        &(weight + buoyancy),
        &(model.hull.centre_of_gravity.cross(&weight) + hydro.centroid.cross(&buoyancy)),
    )
}

/// Thrust T along +x_B at the propeller's position.
#[inline]
fn propeller_wrench(propeller: &PropellerModel, thrust: f64) -> Vector6<f64> {
    let force = Vector3::new(thrust, 0.0, 0.0);
    join(&force, &propeller.position.cross(&force))
}

/// Electrical power from actuator-disk theory: P = T (u_a + v_i)/η_p with
/// v_i = ½(−u_a + √(u_a² + 2T/(ρ A))), u_a = max(0, surge speed through the water).
#[inline]
pub fn propeller_power(propeller: &PropellerModel, thrust: f64, surge: f64, density: f64) -> f64 {
    if thrust <= 0.0 {
        return 0.0;
    }
    let ua = surge.max(0.0);
    let induced = 0.5 * (-ua + (ua * ua + 2.0 * thrust / (density * propeller.disk_area)).sqrt());
    thrust * (ua + induced) / propeller.efficiency
}

/// Joint friction plus the stop spring–damper outside ±limit. The stop only pushes.
///
/// The spring engages smoothly over the first `transition` of penetration δ (its stiffness
/// ramps up as smoothstep(δ/w) = 3x² − 2x³), so the torque is C² in δ and RK4 keeps its order
/// through a contact; past w it is −k (δ − w/2). The damping is weighted the same way.
#[inline]
pub fn joint_torque(joint: &JointModel, rate: f64, limit: f64, angle: f64) -> f64 {
    let friction = -joint.friction * rate;
    let over = angle.abs() - limit;
    if over <= 0.0 {
        return friction;
    }
    let side = angle.signum();
    let (spring, engagement) = stop_ramp(over, joint.stop_transition);
    let push = joint.stop_stiffness * spring + joint.stop_damping * engagement * rate * side;
    friction - side * push.max(0.0)
}

/// (r(δ), r'(δ)) of the C² stop ramp: r = w (x³ − x⁴/2) for x = δ/w < 1, δ − w/2 beyond.
#[inline]
fn stop_ramp(over: f64, transition: f64) -> (f64, f64) {
    if over >= transition {
        return (over - 0.5 * transition, 1.0);
    }
    let x = over / transition;
    (
        transition * x * x * x * (1.0 - 0.5 * x),
        x * x * (3.0 - 2.0 * x),
    )
}

/// Elastic energy stored in a stop penetrated by δ (J): ∫ k r(δ) dδ.
#[inline]
pub fn stop_energy(joint: &JointModel, limit: f64, angle: f64) -> f64 {
    let over = angle.abs() - limit;
    if over <= 0.0 {
        return 0.0;
    }
    let w = joint.stop_transition;
    let k = joint.stop_stiffness;
    if over >= w {
        k * (0.025 * w * w + 0.5 * (over - 0.5 * w) * (over - 0.5 * w))
    } else {
        let x = over / w;
        k * w * w * (0.25 * x.powi(4) - 0.1 * x.powi(5))
    }
}

/// Lift and drag on a vertical foil of the hull at deflection `deflection` (positive: trailing
/// edge to starboard), at its centre of pressure with the water's velocity there (waves and
/// current) relative to the hull's, as a wrench at the body origin (body axes).
///
/// The foil's own axes, for the wings' force law (span along y): x_f along the chord toward
/// the leading edge, (cos δ, −sin δ, 0) in the body; y_f = z_B along the span; z_f = x_f × y_f.
#[inline]
pub fn vertical_foil_load(
    model: &Model,
    sea: &Sea,
    kin: &Kinematics,
    twist: &Vector6<f64>,
    part: &VerticalFoilModel,
    deflection: f64,
    time: f64,
) -> (Vector6<f64>, VerticalFoilLoad) {
    let (s, c) = crate::trig::sin_cos(deflection);
    let chord = Vector3::new(c, -s, 0.0);
    let normal = Vector3::new(-s, -c, 0.0);
    let offset = chord * part.pressure_centre_ahead;
    let r = part.stock + offset;
    let point_velocity = lin(twist) + ang(twist).cross(&r);
    let point = kin.position + kin.rotation * r;
    let water = kin.rotation.tr_mul(&sea.sample(&point, time).velocity);
    let relative = water - point_velocity;
    let in_foil = Vector3::new(chord.dot(&relative), relative.z, normal.dot(&relative));
    let foil = model.foil.force(&in_foil, part.area, model.density);
    let force = chord * foil.force.x + normal * foil.force.z;
    let hinge_torque = offset.x * force.y - offset.y * force.x;
    (
        join(&force, &r.cross(&force)),
        VerticalFoilLoad {
            force,
            foil,
            hinge_torque,
        },
    )
}

/// Lift and drag on wing `i` at its centre of pressure, as a wrench at the hinge (wing axes).
#[inline]
fn wing_load(
    model: &Model,
    sea: &Sea,
    kin: &Kinematics,
    v: &Vector6<f64>,
    i: usize,
    time: f64,
) -> (Vector6<f64>, FoilForce) {
    let wing = &model.wings[i];
    if wing.area == 0.0 {
        return (Vector6::zeros(), FoilForce::default());
    }
    let r = wing.pressure_centre;
    let point_velocity = lin(v) + ang(v).cross(&r);
    let point = kin.wing_point_inertial(i, &r);
    let water = sea.sample(&point, time).velocity;
    let water_in_body = kin.rotation.tr_mul(&water);
    let relative = kin.wings[i].to_child_axes(&water_in_body) - point_velocity;
    let foil = model.foil.force(&relative, wing.area, model.density);
    (join(&foil.force, &r.cross(&foil.force)), foil)
}
