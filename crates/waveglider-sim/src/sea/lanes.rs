//! The spectral sum of a pack of envs in lanes: lane l is env l, component by component.
//!
//! [`LaneTable`] holds the pack's four component tables interleaved (component j of each
//! sea as one four-lane value per field), filled once per pack step call and reused across
//! calls (it grows once to the largest table it has held; nothing is allocated after that).
//! [`spectral_lanes`] then runs, in every lane, exactly the operations of the one-env sum
//! (`super::spectral_sum`) in its order: component j goes into partial sum j mod 4, the packs
//! of four in turn, the sums added as (s₀ + s₁) + (s₂ + s₃) at the end; a sea's padded last
//! pack is added as the one-env sum adds it; where a lane's sea has fewer packs than another
//! lane's, its partial sums are kept by a select (nothing is added, so no bit changes, not
//! even a −0); each lane takes the exact sin/cos where its own bound says so. The result in
//! each lane is bitwise that of the env's own [`super::Sea::sample`].

use nalgebra::Vector3;

use super::incremental::{LaneCells, LanePhasor, LaneTracking, Probe, Tracker};
use super::phasor::{Partials, ProbeState, advance, decide, finish, rotate};
use super::{Sea, WaveSample};
use crate::simd::{Lane, Lane4, Select, WIDTH, exp_neg, sin_cos_lanes};
use crate::trig::{BRANCHLESS_LIMIT, sin_cos};

/// Component j of each of a pack's seas, field by field (lane l: sea l's), as the one-env
/// sum reads them (`spectrum::Pack`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(32))]
pub struct LaneComponent {
    pub(crate) kx: [f64; WIDTH],
    pub(crate) ky: [f64; WIDTH],
    pub(crate) omega: [f64; WIDTH],
    pub(crate) phase: [f64; WIDTH],
    pub(crate) amplitude: [f64; WIDTH],
    pub(crate) speed: [f64; WIDTH],
    pub(crate) k: [f64; WIDTH],
    pub(crate) cos_dir: [f64; WIDTH],
    pub(crate) sin_dir: [f64; WIDTH],
}

/// The interleaved component tables of a pack's seas and their incremental trackers
/// (reused: see the module doc).
#[derive(Debug, Clone, Default)]
pub struct LaneTable {
    components: Vec<LaneComponent>,
    pub(crate) tracking: LaneTracking,
}

/// What the lane sum reads of a pack's spectral seas.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SpectralPack<'a, L: Lane4> {
    /// 4 × `packs` components (a lane's beyond its own packs are zero and never added).
    pub(crate) table: &'a [LaneComponent],
    /// Each lane's number of packs of four components.
    pub(crate) lane_packs: [usize; WIDTH],
    /// The largest of them.
    pub(crate) packs: usize,
    /// Each lane's largest k and ω (the fast path's bound).
    pub(crate) max_wavenumber: L,
    pub(crate) max_frequency: L,
    /// The lanes whose sea is spectral.
    pub(crate) mask: L::Mask,
}

impl LaneTable {
    /// Writes lane `l`'s tracker back (its sea has `sea`'s components).
    pub(crate) fn scatter(&self, l: usize, sea: &Sea, tracker: &mut Tracker) {
        self.tracking
            .scatter(l, tracker, sea.components.packs.len());
    }

    /// Fills the table with the components of `seas` and gathers their `trackers` (no
    /// allocation once it has held as many) and returns their views; None for the first when
    /// no sea is spectral, for the second when none is incremental.
    pub(crate) fn fill<'a, L: Lane4>(
        &'a mut self,
        seas: [&Sea; WIDTH],
        trackers: [&Tracker; WIDTH],
    ) -> (Option<SpectralPack<'a, L>>, Option<LaneCells<'a, L>>) {
        let lane_packs = seas.map(|s| s.components.packs.len());
        let tracking = self.tracking.gather(trackers, lane_packs);
        (Self::fill_components(&mut self.components, seas), tracking)
    }

    /// Fills the table with the components of `seas` (no allocation once it has held as
    /// many) and returns its view when every one of them is spectral.
    pub(crate) fn fill_spectral<'a, L: Lane4>(
        &'a mut self,
        seas: [&Sea; WIDTH],
    ) -> Option<SpectralPack<'a, L>> {
        if !seas.iter().all(|s| s.params.kind.is_spectral()) {
            return None;
        }
        Self::fill_components(&mut self.components, seas)
    }

    fn fill_components<'a, L: Lane4>(
        table: &'a mut Vec<LaneComponent>,
        seas: [&Sea; WIDTH],
    ) -> Option<SpectralPack<'a, L>> {
        let spectral = seas.map(|s| s.params.kind.is_spectral());
        if !spectral.iter().any(|s| *s) {
            return None;
        }
        let lane_packs = seas.map(|s| s.components.packs.len());
        let packs = lane_packs.iter().copied().max().unwrap_or(0);
        table.clear();
        table.resize(packs * WIDTH, LaneComponent::default());
        for (l, sea) in seas.iter().enumerate() {
            for (g, pack) in sea.components.packs.iter().enumerate() {
                for m in 0..WIDTH {
                    let c = &mut table[g * WIDTH + m];
                    c.kx[l] = pack.kx[m];
                    c.ky[l] = pack.ky[m];
                    c.omega[l] = pack.omega[m];
                    c.phase[l] = pack.phase[m];
                    c.amplitude[l] = pack.amplitude[m];
                    c.speed[l] = pack.speed[m];
                    c.k[l] = pack.k[m];
                    c.cos_dir[l] = pack.cos_dir[m];
                    c.sin_dir[l] = pack.sin_dir[m];
                }
            }
        }
        Some(SpectralPack {
            table,
            lane_packs,
            packs,
            max_wavenumber: L::from_array(seas.map(|s| s.components.max_wavenumber)),
            max_frequency: L::from_array(seas.map(|s| s.components.max_frequency)),
            mask: L::mask_from_array(spectral),
        })
    }
}

/// Where each lane takes the exact sin/cos: its own bound, as [`super::Sea::spectral`]
/// computes it.
#[inline(always)]
pub(crate) fn exact_lanes<L: Lane4>(s: &SpectralPack<'_, L>, p: &Vector3<L>, t: L) -> L::Mask {
    let bound = s.max_wavenumber * (p.x.abs() + p.y.abs())
        + s.max_frequency * t.abs()
        + L::splat(2.0 * std::f64::consts::PI);
    bound.ge(L::splat(BRANCHLESS_LIMIT))
}

/// (sin θ, cos θ) per lane: branch-free, or the scalar function in the lanes of `exact`.
#[inline(always)]
pub(crate) fn sin_cos_masked<L: Lane4>(theta: L, exact: L::Mask, any_exact: bool) -> (L, L) {
    let (s, c) = sin_cos_lanes(theta);
    if !any_exact {
        return (s, c);
    }
    let (e, th) = (L::mask_to_array(exact), theta.to_array());
    let (s, c) = (s.to_array(), c.to_array());
    L::from_lane_pairs(|l| if e[l] { sin_cos(th[l]) } else { (s[l], c[l]) })
}

/// The lanes where group `g` (components 4g … 4g + 3) belongs to the lane's sea.
#[inline(always)]
pub(crate) fn live_lanes<L: Lane4>(lane_packs: &[usize; WIDTH], g: usize) -> L::Mask {
    L::mask_from_array(lane_packs.map(|n| g < n))
}

/// `acc + term` in the live lanes, `acc` elsewhere.
#[inline(always)]
pub(crate) fn add_live<L: Lane>(acc: L, term: L, all: bool, live: L::Mask) -> L {
    if all {
        acc + term
    } else {
        L::select(live, acc + term, acc)
    }
}

/// `acc − term` in the live lanes, `acc` elsewhere.
#[inline(always)]
pub(crate) fn sub_live<L: Lane>(acc: L, term: L, all: bool, live: L::Mask) -> L {
    if all {
        acc - term
    } else {
        L::select(live, acc - term, acc)
    }
}

/// The spectral sum at `p`, `t` in every lane (current not included), bitwise each lane's
/// one-env sum.
#[inline(always)]
pub(crate) fn spectral_lanes<L: Lane4>(
    s: &SpectralPack<'_, L>,
    p: &Vector3<L>,
    t: L,
) -> WaveSample<L> {
    let exact = exact_lanes(s, p, t);
    let any_exact = L::any(exact);
    let depth = p.z.max(L::zero());
    let zero = L::zero();
    let mut acc: Partials<L> = [[zero; 4]; WIDTH];
    for g in 0..s.packs {
        let live = live_lanes::<L>(&s.lane_packs, g);
        let all = L::all(live);
        let group = &s.table[g * WIDTH..(g + 1) * WIDTH];
        for (a, c) in acc.iter_mut().zip(group) {
            let v = L::from_array;
            let theta = v(c.kx) * p.x + v(c.ky) * p.y - v(c.omega) * t + v(c.phase);
            let (sin, cos) = sin_cos_masked(theta, exact, any_exact);
            a[0] = add_live(a[0], v(c.amplitude) * cos, all, live);
            let orbital = v(c.speed) * exp_neg(-v(c.k) * depth);
            let horizontal = orbital * cos;
            a[1] = add_live(a[1], horizontal * v(c.cos_dir), all, live);
            a[2] = add_live(a[2], horizontal * v(c.sin_dir), all, live);
            a[3] = sub_live(a[3], orbital * sin, all, live);
        }
    }
    finish(&acc)
}

/// The incremental sample at `probe` in every lane (current not included): each lane
/// advances its own phasors or, where its decision says so (or its sea is direct), takes the
/// direct sum and sets them from it, bitwise the one-env incremental sample
/// ([`super::incremental`]).
#[inline(always)]
pub(crate) fn incremental_lanes<L: Lane4>(
    s: &SpectralPack<'_, L>,
    cells: &LaneCells<'_, L>,
    probe: Probe,
    p: &Vector3<L>,
    t: L,
) -> WaveSample<L> {
    let state = &cells.probes[probe as usize];
    let last = state.get();
    let v = L::from_array;
    let last_lanes = ProbeState {
        x: v(last.x),
        y: v(last.y),
        d: v(last.d),
        t: v(last.t),
        since: v(last.since),
    };
    let step = decide(
        &last_lanes,
        p,
        t,
        s.max_wavenumber,
        s.max_frequency,
        cells.keys,
    );
    let go = step.advance & cells.enabled;
    let (any_advance, all_advance) = (L::any(go), L::all(go));
    let any_exact = L::any(step.exact);
    let keyed = step.key_half | step.key_full;
    let (any_key, all_key) = (L::any(keyed), L::all(keyed));
    let depth = step.depth;
    let (one, zero) = (L::one(), L::zero());
    let n = cells.components;
    let phasors = &cells.phasors[probe as usize * n..(probe as usize + 1) * n];
    let mut acc: Partials<L> = [[zero; 4]; WIDTH];
    for g in 0..s.packs {
        let live = live_lanes::<L>(&s.lane_packs, g);
        let all = L::all(live);
        let group = &s.table[g * WIDTH..(g + 1) * WIDTH];
        for (m, (a, c)) in acc.iter_mut().zip(group).enumerate() {
            let j = g * WIDTH + m;
            let cell = &phasors[j];
            let direct = (!all_advance).then(
                #[inline(always)]
                || {
                    let theta = v(c.kx) * p.x + v(c.ky) * p.y - v(c.omega) * t + v(c.phase);
                    let (sin, cos) = sin_cos_masked(theta, step.exact, any_exact);
                    (cos, sin, exp_neg(-v(c.k) * depth))
                },
            );
            let advanced = any_advance.then(
                #[inline(always)]
                || {
                    let old = cell.get();
                    let (pc, ps) = (v(old.c), v(old.s));
                    let (c1, s1) = if any_key {
                        let (h, f) = (&cells.rotors[j], &cells.rotors[n + j]);
                        let rc = L::select(step.key_full, v(f.0), v(h.0));
                        let rs = L::select(step.key_full, v(f.1), v(h.1));
                        let turned = rotate(pc, ps, rc, rs);
                        if all_key {
                            turned
                        } else {
                            Select::select(keyed, turned, (pc, ps))
                        }
                    } else {
                        (pc, ps)
                    };
                    advance(
                        (c1, s1, v(old.d)),
                        v(c.kx),
                        v(c.ky),
                        v(c.omega),
                        v(c.k),
                        &step.delta,
                    )
                },
            );
            let (cs, sin, d) = match (advanced, direct) {
                (Some(x), Some(y)) => Select::select(go, (x.0, (x.1, x.2)), (y.0, (y.1, y.2))),
                (Some(x), None) => (x.0, (x.1, x.2)),
                (None, Some(y)) => (y.0, (y.1, y.2)),
                (None, None) => unreachable!("every lane advances or not"),
            }
            .flatten3();
            cell.set(LanePhasor {
                c: cs.to_array(),
                s: sin.to_array(),
                d: d.to_array(),
            });
            a[0] = add_live(a[0], v(c.amplitude) * cs, all, live);
            let orbital = v(c.speed) * d;
            let horizontal = orbital * cs;
            a[1] = add_live(a[1], horizontal * v(c.cos_dir), all, live);
            a[2] = add_live(a[2], horizontal * v(c.sin_dir), all, live);
            a[3] = sub_live(a[3], orbital * sin, all, live);
        }
    }
    let since = L::select(go, last_lanes.since + one, zero);
    state.set(ProbeState {
        x: p.x.to_array(),
        y: p.y.to_array(),
        d: depth.to_array(),
        t: t.to_array(),
        since: since.to_array(),
    });
    finish(&acc)
}

/// (a, (b, c)) as (a, b, c).
trait Flatten3<T> {
    fn flatten3(self) -> (T, T, T);
}

impl<T> Flatten3<T> for (T, (T, T)) {
    #[inline(always)]
    fn flatten3(self) -> (T, T, T) {
        (self.0, self.1.0, self.1.1)
    }
}
