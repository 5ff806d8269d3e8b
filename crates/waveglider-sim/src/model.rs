//! The derived model: everything the physics needs, computed once from a [`Config`].
//!
//! Nothing here changes during a rollout; a new config means a new `Model`.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::error::ConfigError;
use crate::foil::Foil;
use crate::ocean::Wave;
use crate::params::{BuoyancyModel, Config};
use crate::spatial::{RigidInertia, skew};

/// Index of the joint axis (+y of the wing frame) in a Fossen-order spatial vector.
pub const JOINT_AXIS: usize = 4;

/// Hull quantities.
#[derive(Debug, Clone, PartialEq)]
pub struct HullModel {
    /// (a, b, c) semi-axes (m).
    pub semi_axes: Vector3<f64>,
    /// V_dry (m³).
    pub dry_volume: f64,
    /// m (kg).
    pub mass: f64,
    /// r_G (m, body).
    pub centre_of_gravity: Vector3<f64>,
    /// M_RB at the body origin (Fossen order).
    pub rigid_inertia: Matrix6<f64>,
    /// M_A diagonal.
    pub added_mass: Vector6<f64>,
    /// M_RB + M_A: the hull's inertia against acceleration.
    pub total_inertia: Matrix6<f64>,
    /// The part of the vehicle's composite inertia at the body origin that does not depend on
    /// the joint angles: M_RB + M_A plus both wings' masses in the linear block.
    pub fixed_vehicle_inertia: Matrix6<f64>,
    /// D_l diagonal.
    pub linear_damping: Vector6<f64>,
    /// D_q diagonal.
    pub quadratic_damping: Vector6<f64>,
    /// Buoyancy model.
    pub buoyancy_model: BuoyancyModel,
    /// Slices of the strip model.
    pub strip_slices: usize,
}

/// One wing's quantities (wing frame: origin on the hinge at mid-span, x toward the leading
/// edge at q = 0, y along the hinge axis = y_B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingModel {
    /// Hinge point in the body frame (m).
    pub hinge: Vector3<f64>,
    /// The wing as a rigid body, in wing axes.
    pub body: RigidInertia,
    /// Its 6×6 spatial inertia at the hinge, wing axes.
    pub inertia: Matrix6<f64>,
    /// I S, the column of that inertia along the joint axis (its momentum per unit joint rate).
    pub joint_axis_inertia: Vector6<f64>,
    /// Centre of pressure in wing axes (m).
    pub pressure_centre: Vector3<f64>,
    /// S used by the foil forces (m²).
    pub area: f64,
}

/// Joint and stop quantities, in SI and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointModel {
    /// Viscous friction (N m s/rad).
    pub friction: f64,
    /// Configured stop angle (rad).
    pub limit: f64,
    /// Largest commandable stop angle (rad).
    pub limit_max: f64,
    /// Stop rate (rad/s).
    pub limit_rate: f64,
    /// Stop stiffness (N m/rad).
    pub stop_stiffness: f64,
    /// Stop damping (N m s/rad).
    pub stop_damping: f64,
    /// Penetration over which the stop engages smoothly (rad).
    pub stop_transition: f64,
}

/// Propeller quantities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropellerModel {
    /// T_max (N).
    pub max_thrust: f64,
    /// Lag time constant (s).
    pub time_constant: f64,
    /// Disk area π D²/4 (m²).
    pub disk_area: f64,
    /// η_p.
    pub efficiency: f64,
    /// Point of application (m, body).
    pub position: Vector3<f64>,
}

/// The complete derived model.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The configuration it was built from.
    pub config: Config,
    /// The wave.
    pub wave: Wave,
    /// ρ (kg/m³).
    pub density: f64,
    /// g (m/s²).
    pub gravity: f64,
    /// The hull.
    pub hull: HullModel,
    /// Wing 1 (starboard, +y) and wing 2 (port, −y).
    pub wings: [WingModel; 2],
    /// Joints.
    pub joint: JointModel,
    /// Propeller.
    pub propeller: PropellerModel,
    /// Lift and drag tables.
    pub foil: Foil,
}

impl Model {
    /// Validates `config` and derives the model.
    pub fn new(config: Config) -> Result<Self, ConfigError> {
        config.validate()?;
        let mut hull = hull_model(&config);
        let wings = [wing_model(&config, 1.0), wing_model(&config, -1.0)];
        for wing in &wings {
            for k in 0..3 {
                hull.fixed_vehicle_inertia[(k, k)] += wing.body.mass;
            }
        }
        let j = &config.joint;
        let joint = JointModel {
            friction: j.friction_n_m_s_rad,
            limit: j.limit_deg.to_radians(),
            limit_max: j.limit_max_deg.to_radians(),
            limit_rate: j.limit_rate_deg_s.to_radians(),
            stop_stiffness: j.stop_stiffness_n_m_rad,
            stop_damping: j.stop_damping_n_m_s_rad,
            stop_transition: j.stop_transition_deg.to_radians(),
        };
        let p = &config.propeller;
        let propeller = PropellerModel {
            max_thrust: p.max_thrust_n,
            time_constant: p.time_constant_s,
            disk_area: std::f64::consts::PI * p.disk_diameter_m * p.disk_diameter_m / 4.0,
            efficiency: p.efficiency,
            position: Vector3::from(p.position_m),
        };
        Ok(Model {
            wave: Wave::new(&config.sea),
            density: config.sea.density_kg_m3,
            gravity: config.sea.gravity_m_s2,
            hull,
            wings,
            joint,
            propeller,
            foil: Foil::default(),
            config,
        })
    }
}

fn hull_model(config: &Config) -> HullModel {
    let h = &config.hull;
    let semi_axes = Vector3::from(h.semi_axes_m);
    let mass = config.hull_mass();
    let r_g = Vector3::from(h.centre_of_gravity_m);
    let [a, b, c] = h.semi_axes_m;
    let inertia_origin = match h.inertia_kg_m2 {
        Some(i) => Vector3::from(i),
        None => Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (mass / 5.0),
    };
    // M_RB at the origin (Fossen 2.91), with the paper's rotational inertia taken at the origin.
    let s = skew(&r_g);
    let mut rigid = Matrix6::zeros();
    rigid
        .fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * mass));
    rigid.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-mass * s));
    rigid.fixed_view_mut::<3, 3>(3, 0).copy_from(&(mass * s));
    rigid
        .fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&Matrix3::from_diagonal(&inertia_origin));
    let added_mass = Vector6::from_row_slice(&h.added_mass);
    HullModel {
        semi_axes,
        dry_volume: config.hull_dry_volume(),
        mass,
        centre_of_gravity: r_g,
        rigid_inertia: rigid,
        added_mass,
        total_inertia: rigid + Matrix6::from_diagonal(&added_mass),
        fixed_vehicle_inertia: rigid + Matrix6::from_diagonal(&added_mass),
        linear_damping: Vector6::from_row_slice(&h.linear_damping),
        quadratic_damping: Vector6::from_row_slice(&h.quadratic_damping),
        buoyancy_model: h.buoyancy_model,
        strip_slices: h.strip_slices,
    }
}

fn wing_model(config: &Config, side: f64) -> WingModel {
    let w = &config.wing;
    let (c, span, t, m) = (w.chord_m, w.span_m, w.thickness_m, w.mass_kg);
    // x_w points toward the leading edge; the hinge is `hinge_chord_fraction` chords behind it.
    let leading_edge = w.hinge_chord_fraction * c;
    let centroid = Vector3::new(leading_edge - 0.5 * c, 0.0, 0.0);
    let pressure_centre = Vector3::new(
        leading_edge - w.pressure_centre_chord_fraction * c,
        0.0,
        0.0,
    );
    let box_inertia = Matrix3::from_diagonal(&Vector3::new(
        m * (span * span + t * t) / 12.0,
        m * (c * c + t * t) / 12.0,
        m * (c * c + span * span) / 12.0,
    ));
    let body = RigidInertia {
        mass: m,
        com: centroid,
        inertia_com: box_inertia,
    };
    WingModel {
        hinge: Vector3::new(w.hinge_m[0], side * w.hinge_m[1], w.hinge_m[2]),
        body,
        inertia: body.matrix(),
        joint_axis_inertia: body.matrix().column(JOINT_AXIS).into_owned(),
        pressure_centre,
        area: w.area_factor * c * span,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_literal_mass_matrix_is_the_papers() {
        let m = Model::new(Config::paper_literal()).unwrap();
        let rb = m.hull.rigid_inertia;
        assert!((rb[(0, 0)] - 30.0).abs() < 1e-9);
        assert!((rb[(0, 4)] - 1.5).abs() < 1e-9);
        assert!((rb[(1, 3)] + 1.5).abs() < 1e-9);
        assert!((rb[(4, 0)] - 1.5).abs() < 1e-9);
        assert!((rb[(4, 4)] - 7.3).abs() < 1e-12);
        assert!((rb - rb.transpose()).norm() < 1e-15);
    }

    #[test]
    fn derived_inertia_reproduces_the_papers_value() {
        let m = Model::new(Config::paper_literal()).unwrap();
        let mut c = Config::paper_literal();
        c.hull.inertia_kg_m2 = None;
        let derived = Model::new(c).unwrap();
        assert!((derived.hull.rigid_inertia[(4, 4)] - m.hull.rigid_inertia[(4, 4)]).abs() < 0.01);
    }

    #[test]
    fn wings_mirror_and_hinge_at_leading_edge() {
        let m = Model::new(Config::calibrated()).unwrap();
        assert_eq!(m.wings[0].hinge.y, -m.wings[1].hinge.y);
        assert!((m.wings[0].body.com.x + 0.1).abs() < 1e-15);
        assert!((m.wings[0].pressure_centre.x + 0.05).abs() < 1e-15);
    }
}
