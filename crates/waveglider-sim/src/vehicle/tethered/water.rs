//! The water as the `"local"` reading sees it through one physics step ([`NearWater`]): the
//! sea summed once per step near each of the float, the umbilical's middle and the sub
//! ([`LocalFlow`]), each RK4 stage's sample there shifted from it — to second order in the
//! offset for the surface's height, first order for the velocity and first order in time
//! (a stage is at most one step, 10 ms, from the sum: ω dt ≤ 0.04 for the study's shortest
//! waves, so the time expansion's error is below 10⁻³ of a component).

use nalgebra::{Matrix3, Vector3};

use crate::hull::Hydrostatics;
use crate::sea::{Flow, FlowSample, LocalFlow, Sea, Water, WaveSample};

use super::physics::{Coordinates, FLOAT_POSITION, Physics, SUB_POSITION, tether_ends};

/// How far from a summed point a sample may be and still be shifted from it (m): a body
/// moves at most 15 cm in an accepted step; the umbilical is at least 2 m long, so its
/// middle is at least 1 m from either body.
const REACH_M: f64 = 0.3;

/// The sea near the float, the umbilical's middle and the sub for one physics step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NearWater<'a> {
    sea: &'a Sea,
    time: f64,
    near: [(Vector3<f64>, LocalFlow); 3],
}

impl<'a> NearWater<'a> {
    /// Summed at time `t` near the bodies of `y`.
    pub(crate) fn new(sea: &'a Sea, ph: &Physics, t: f64, y: &Coordinates) -> Self {
        let (fa, sa) = tether_ends(ph, y);
        let at = [
            super::physics::v3(y, FLOAT_POSITION),
            (fa + sa) * 0.5,
            super::physics::v3(y, SUB_POSITION),
        ];
        NearWater {
            sea,
            time: t,
            near: at.map(|p| (p, sea.local_flow(&p, t))),
        }
    }

    /// The local flow at `p` and `t`, shifted from the nearest summed point within reach, or
    /// summed there (a sample the derivative does not take).
    #[inline(always)]
    fn at(&self, p: &Vector3<f64>, t: f64) -> LocalFlow {
        for (centre, flow) in &self.near {
            let d = p - centre;
            if d.norm_squared() <= REACH_M * REACH_M {
                return flow.shifted(&d, t - self.time);
            }
        }
        self.sea.local_flow(p, t)
    }
}

impl Flow<f64> for NearWater<'_> {
    #[inline]
    fn sample_flow(&self, p: &Vector3<f64>, t: f64) -> FlowSample {
        self.at(p, t).flow
    }
    fn stretched(&self) -> bool {
        false
    }
}

impl Water<f64> for NearWater<'_> {
    #[inline]
    fn sample(&self, p: &Vector3<f64>, t: f64) -> WaveSample {
        let f = self.at(p, t).flow;
        WaveSample {
            height: f.height,
            velocity: f.velocity,
        }
    }
    fn strip_hydrostatics(
        &self,
        semi_axes: &Vector3<f64>,
        rotation: &Matrix3<f64>,
        position: &Vector3<f64>,
        time: f64,
        slices: usize,
    ) -> Hydrostatics {
        self.sea
            .strip_hydrostatics(semi_axes, rotation, position, time, slices)
    }
    fn current_velocity(&self) -> Vector3<f64> {
        Water::<f64>::current_velocity(self.sea)
    }
    fn current_flowing(&self) -> bool {
        Water::<f64>::current_flowing(self.sea)
    }
    #[inline]
    fn local_flow(&self, p: &Vector3<f64>, t: f64) -> LocalFlow {
        self.at(p, t)
    }
}
