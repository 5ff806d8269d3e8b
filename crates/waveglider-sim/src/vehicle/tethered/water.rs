//! The water as the `"local"` reading sees it through one physics step ([`NearWater`]): the
//! sea summed once per step near each of the float, the umbilical's middle and the sub
//! ([`LocalFlow`]), each RK4 stage's sample there shifted from it — to second order in the
//! offset for the surface's height, first order for the velocity and first order in time
//! (a stage is at most one step, 10 ms, from the sum: ω dt ≤ 0.04 for the study's shortest
//! waves, so the time expansion's error is below 10⁻³ of a component).

use nalgebra::{Matrix3, Vector3};

use crate::hull::Hydrostatics;
use crate::sea::flow::local_flow_lanes;
use crate::sea::lanes::SpectralPack;
use crate::sea::{Flow, FlowSample, LocalFlow, Sea, Water, WaveSample};
use crate::simd::{Lane, Lane4, Pack, Select, WIDTH, dot, lane_of, mat_vec, scaled};

use super::physics::{
    Coordinates, FLOAT_ATTITUDE, FLOAT_POSITION, Physics, SUB_ATTITUDE, SUB_POSITION,
    TetheredWater, rotation_lanes, splat3, v3,
};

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

/// Where the sums are taken for the coordinates `y`: the float's centre, the umbilical's
/// middle (between its attachments) and the sub's centre.
#[inline(always)]
fn centres<T: Lane>(ph: &Physics, y: &Coordinates<T>) -> [Vector3<T>; 3] {
    let (pf, ps) = (v3(y, FLOAT_POSITION), v3(y, SUB_POSITION));
    let fa = pf
        + mat_vec(
            &rotation_lanes(y, FLOAT_ATTITUDE).0,
            &splat3(&ph.float_attachment),
        );
    let sa = ps
        + mat_vec(
            &rotation_lanes(y, SUB_ATTITUDE).0,
            &splat3(&ph.sub_attachment),
        );
    [pf, scaled(&(fa + sa), T::splat(0.5)), ps]
}

/// The local flow at `p` and `t` shifted from the first of the `near` sums (taken at
/// `time`) within reach, per lane, and the lanes that have one.
#[inline(always)]
fn shifted_from_nearest<T: Lane>(
    near: &[(Vector3<T>, LocalFlow<T>); 3],
    time: T,
    p: &Vector3<T>,
    t: T,
) -> (LocalFlow<T>, T::Mask) {
    let reach = T::splat(REACH_M * REACH_M);
    let tau = t - time;
    let d = p - near[0].0;
    let mut found = dot(&d, &d).le(reach);
    let mut out = near[0].1.shifted(&d, tau);
    if T::all(found) {
        return (out, found);
    }
    for (centre, flow) in &near[1..] {
        let d = p - centre;
        let here = dot(&d, &d).le(reach) & !found;
        if T::any(here) {
            out = Select::select(here, flow.shifted(&d, tau), out);
            found = found | here;
        }
    }
    (out, found)
}

impl<'a> NearWater<'a> {
    /// Summed at time `t` near the bodies of `y`.
    pub(crate) fn new(sea: &'a Sea, ph: &Physics, t: f64, y: &Coordinates) -> Self {
        NearWater {
            sea,
            time: t,
            near: centres(ph, y).map(|p| (p, sea.local_flow(&p, t))),
        }
    }

    /// The local flow at `p` and `t`, shifted from the nearest summed point within reach, or
    /// summed there (a sample the derivative does not take).
    #[inline(always)]
    fn at(&self, p: &Vector3<f64>, t: f64) -> LocalFlow {
        match shifted_from_nearest(&self.near, self.time, p, t) {
            (flow, true) => flow,
            (_, false) => self.sea.local_flow(p, t),
        }
    }
}

/// What a pack's water is made of through one call: each lane's sea, their components
/// interleaved when every one is spectral, and their currents.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PackSeas<'a, L: Lane4> {
    seas: [&'a Sea; WIDTH],
    spectral: Option<SpectralPack<'a, L>>,
    current: Vector3<L>,
    flowing: L::Mask,
}

impl<'a, L: Lane4> PackSeas<'a, L> {
    /// Of `seas`, their components in `table`'s view `spectral` (every one spectral) or None.
    pub(crate) fn new(seas: [&'a Sea; WIDTH], spectral: Option<SpectralPack<'a, L>>) -> Self {
        let current = seas.map(|s| s.current().velocity);
        PackSeas {
            seas,
            spectral,
            current: Pack::pack(current.each_ref()),
            flowing: L::mask_from_array(seas.map(|s| s.current().is_flowing())),
        }
    }

    /// Each lane's [`Sea::local_flow`] at `p` and `t`: summed in lanes when every sea is
    /// spectral, else lane by lane.
    #[inline(always)]
    fn local_flow(&self, p: &Vector3<L>, t: L) -> LocalFlow<L> {
        match &self.spectral {
            Some(s) => {
                let mut out = local_flow_lanes(s, p, t);
                if L::any(self.flowing) {
                    let v = out.flow.velocity + self.current;
                    out.flow.velocity = Select::select(self.flowing, v, out.flow.velocity);
                }
                out
            }
            None => {
                let times = t.to_array();
                let summed: [LocalFlow; WIDTH] =
                    std::array::from_fn(|l| self.seas[l].local_flow(&lane_of(p, l), times[l]));
                Pack::pack(summed.each_ref())
            }
        }
    }
}

/// [`NearWater`] for a pack of gliders in lanes: lane l's sums are those of its own sea near
/// its own bodies, each stage's sample shifted from them as one glider's is (the same bits).
#[derive(Debug, Clone, Copy)]
pub(crate) struct NearWaterPack<'a, L: Lane4> {
    seas: &'a PackSeas<'a, L>,
    time: L,
    near: [(Vector3<L>, LocalFlow<L>); 3],
}

impl<'a, L: Lane4> NearWaterPack<'a, L> {
    /// Summed at lane l's time near lane l's bodies, each in its own sea.
    #[inline(always)]
    pub(crate) fn new(seas: &'a PackSeas<'a, L>, ph: &Physics, t: L, y: &Coordinates<L>) -> Self {
        let [pf, mid, ps] = centres(ph, y);
        let near = [
            (pf, seas.local_flow(&pf, t)),
            (mid, seas.local_flow(&mid, t)),
            (ps, seas.local_flow(&ps, t)),
        ];
        NearWaterPack {
            seas,
            time: t,
            near,
        }
    }

    /// [`NearWater`]'s reading in every lane.
    #[inline(always)]
    fn at(&self, p: &Vector3<L>, t: L) -> LocalFlow<L> {
        let (flow, found) = shifted_from_nearest(&self.near, self.time, p, t);
        if L::all(found) {
            return flow;
        }
        Select::select(found, flow, self.seas.local_flow(p, t))
    }
}

impl<L: Lane4> TetheredWater<L> for NearWaterPack<'_, L> {
    #[inline(always)]
    fn flow(&self, p: &Vector3<L>, t: L) -> FlowSample<L> {
        self.at(p, t).flow
    }
    #[inline(always)]
    fn local(&self, p: &Vector3<L>, t: L) -> LocalFlow<L> {
        self.at(p, t)
    }
    #[inline(always)]
    fn velocity(&self, p: &Vector3<L>, t: L) -> Vector3<L> {
        self.at(p, t).flow.velocity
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
