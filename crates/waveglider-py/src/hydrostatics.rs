//! `waveglider.hydrostatics`: the closed-form submerged volume at a pose.

use nalgebra::{UnitQuaternion, Vector3};
use pyo3::prelude::*;
use waveglider_sim::hull::pose_hydrostatics;

use crate::args;
use crate::config::config_from_py;
use crate::errors::invalid_input;

fn finite3(name: &str, v: [f64; 3]) -> PyResult<Vector3<f64>> {
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(invalid_input(format!(
            "{name}[{i}] must be finite, got {}",
            v[i]
        )));
    }
    Ok(Vector3::from(v))
}

/// hydrostatics(position, rpy, surface_z, config=None) -> (volume_m3, centre_ned)
///
/// Submerged volume of the hull and its centre of buoyancy, inertial NED, under a horizontal
/// water plane at z = surface_z.
#[pyfunction]
#[pyo3(signature = (position, rpy, surface_z, config=None))]
pub fn hydrostatics(
    #[pyo3(from_py_with = args::position)] position: [f64; 3],
    #[pyo3(from_py_with = args::rpy)] rpy: [f64; 3],
    #[pyo3(from_py_with = args::surface_z)] surface_z: f64,
    config: Option<&Bound<'_, PyAny>>,
) -> PyResult<(f64, (f64, f64, f64))> {
    let p = finite3("position", position)?;
    let a = finite3("rpy", rpy)?;
    if !surface_z.is_finite() {
        return Err(invalid_input(format!(
            "surface_z must be finite, got {surface_z}"
        )));
    }
    let cfg = config_from_py(config)?;
    let rotation = UnitQuaternion::from_euler_angles(a.x, a.y, a.z)
        .to_rotation_matrix()
        .into_inner();
    let (v, c) = pose_hydrostatics(
        &Vector3::from(cfg.hull.semi_axes_m),
        &p,
        &rotation,
        surface_z,
    );
    Ok((v, (c.x, c.y, c.z)))
}
