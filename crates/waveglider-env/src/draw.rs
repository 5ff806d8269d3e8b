//! What a reset draws: the regular sea of the upwave task ([`SeaState`]) or the episode of
//! an irregular-sea task ([`Episode`]: sea, current, goals, model factors), and the reset
//! options that fix some of it instead ([`ResetOptions`]). All of it plain data, so a saved
//! env restores bitwise.

use waveglider_sim::model::Perturbation;

use crate::config::MAX_WAYPOINTS;

/// Most reset options a task takes.
pub const MAX_RESET_OPTIONS: usize = 8;

/// The episode of an irregular-sea task: what its reset drew (all of it plain data, so a
/// saved env restores bitwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Episode {
    /// H_s (m).
    pub significant_height_m: f64,
    /// T_p (s).
    pub peak_period_s: f64,
    /// Mean direction the waves travel toward (deg, compass, from +x).
    pub direction_deg: f64,
    /// s of the cos-2s spreading.
    pub spreading_s: f64,
    /// Current speed (m/s).
    pub current_speed_m_s: f64,
    /// Direction the current flows toward (deg).
    pub current_direction_deg: f64,
    /// Seed of the sea's phases and directions.
    pub sea_seed: u64,
    /// The goals (x, y) in m: the waypoints in order, or the station as the first.
    pub waypoints: [[f64; 2]; MAX_WAYPOINTS],
    /// Goals in use.
    pub waypoint_count: u32,
    /// Index of the active goal (= `waypoint_count` once the last is reached).
    pub active: u32,
    /// The model factors of this episode.
    pub perturbation: Perturbation,
}

impl Default for Episode {
    fn default() -> Self {
        Episode {
            significant_height_m: 0.6,
            peak_period_s: 3.0,
            direction_deg: 0.0,
            spreading_s: 10.0,
            current_speed_m_s: 0.0,
            current_direction_deg: 0.0,
            sea_seed: 0,
            waypoints: [[0.0; 2]; MAX_WAYPOINTS],
            waypoint_count: 0,
            active: 0,
            perturbation: Perturbation::NONE,
        }
    }
}

impl Episode {
    /// Number of f64 values of [`Episode::to_array`].
    pub const LEN: usize = 9 + 2 * MAX_WAYPOINTS + 6;

    /// Every value as f64 (the seed and counts exactly: they are below 2⁵³ or split), for
    /// saving: [H_s, T_p, direction, s, current speed, current direction, seed high 32 bits,
    /// seed low 32 bits, count·2¹⁶ + active, waypoints (x, y)…, perturbation…].
    pub fn to_array(&self) -> [f64; Episode::LEN] {
        let mut a = [0.0; Episode::LEN];
        a[0] = self.significant_height_m;
        a[1] = self.peak_period_s;
        a[2] = self.direction_deg;
        a[3] = self.spreading_s;
        a[4] = self.current_speed_m_s;
        a[5] = self.current_direction_deg;
        a[6] = (self.sea_seed >> 32) as f64;
        a[7] = (self.sea_seed & 0xffff_ffff) as f64;
        a[8] = f64::from(self.waypoint_count) * 65536.0 + f64::from(self.active);
        for (k, w) in self.waypoints.iter().enumerate() {
            a[9 + 2 * k] = w[0];
            a[10 + 2 * k] = w[1];
        }
        a[9 + 2 * MAX_WAYPOINTS..].copy_from_slice(&self.perturbation.to_array());
        a
    }

    /// The episode from [`Episode::to_array`], or a message naming the bad entry.
    pub fn from_array(a: &[f64]) -> Result<Self, String> {
        if a.len() != Episode::LEN {
            return Err(format!(
                "`state.episode` must have {} values, got {}",
                Episode::LEN,
                a.len()
            ));
        }
        if let Some(i) = a.iter().position(|v| !v.is_finite()) {
            return Err(format!("`state.episode[{i}]` must be finite, got {}", a[i]));
        }
        let whole = |i: usize, max: f64| {
            if a[i] >= 0.0 && a[i] <= max && a[i].fract() == 0.0 {
                Ok(a[i] as u64)
            } else {
                Err(format!(
                    "`state.episode[{i}]` must be a whole number in [0, {max}], got {}",
                    a[i]
                ))
            }
        };
        let seed = (whole(6, 4294967295.0)? << 32) | whole(7, 4294967295.0)?;
        let counts = whole(8, 65536.0 * MAX_WAYPOINTS as f64 + MAX_WAYPOINTS as f64)?;
        let (count, active) = ((counts >> 16) as u32, (counts & 0xffff) as u32);
        if count as usize > MAX_WAYPOINTS || active > count {
            return Err(format!(
                "`state.episode[8]` holds {count} goals with {active} active: at most \
                 {MAX_WAYPOINTS} goals, active ≤ count"
            ));
        }
        let mut waypoints = [[0.0; 2]; MAX_WAYPOINTS];
        for (k, w) in waypoints.iter_mut().enumerate() {
            *w = [a[9 + 2 * k], a[10 + 2 * k]];
        }
        let mut p = [0.0; 6];
        p.copy_from_slice(&a[9 + 2 * MAX_WAYPOINTS..]);
        Ok(Episode {
            significant_height_m: a[0],
            peak_period_s: a[1],
            direction_deg: a[2],
            spreading_s: a[3],
            current_speed_m_s: a[4],
            current_direction_deg: a[5],
            sea_seed: seed,
            waypoints,
            waypoint_count: count,
            active,
            perturbation: Perturbation::from_array(p),
        })
    }

    /// The active goal, if any is left.
    pub fn goal(&self) -> Option<[f64; 2]> {
        (self.active < self.waypoint_count).then(|| self.waypoints[self.active as usize])
    }

    /// The goal the glider is measured against: the active one, or after the last waypoint
    /// the last (None without goals).
    pub fn target(&self) -> Option<[f64; 2]> {
        let last = self.waypoint_count.min(self.active + 1).checked_sub(1)?;
        Some(self.waypoints[last as usize])
    }
}

/// The sea of one episode.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SeaState {
    /// A (m).
    pub amplitude: f64,
    /// ω_w (rad/s).
    pub frequency: f64,
    /// φ₀ (rad).
    pub phase: f64,
}

/// Values that fix parts of the next episode instead of drawing them, by option name (the
/// names and ranges are the task's, [`crate::tasks::Task::reset_options`]); at most
/// [`MAX_RESET_OPTIONS`], no allocation.
///
/// ```
/// use waveglider_env::draw::ResetOptions;
/// let o = ResetOptions::default().with("amplitude", 0.2).with("phase", 0.0);
/// assert_eq!(o.get("amplitude"), Some(0.2));
/// assert_eq!(o.get("frequency"), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ResetOptions {
    entries: [Option<(&'static str, f64)>; MAX_RESET_OPTIONS],
}

impl ResetOptions {
    /// These options with `name` set to `value` (replacing an earlier value of `name`).
    ///
    /// # Panics
    /// When more than [`MAX_RESET_OPTIONS`] different names are set.
    pub fn with(mut self, name: &'static str, value: f64) -> Self {
        let slot = self
            .entries
            .iter()
            .position(|e| e.is_none_or(|(n, _)| n == name))
            .expect("at most MAX_RESET_OPTIONS reset options");
        self.entries[slot] = Some((name, value));
        self
    }

    /// The value given for `name`, if any.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.iter().find(|(n, _)| *n == name).map(|(_, v)| v)
    }

    /// Every option given, in the order set.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        self.entries.iter().flatten().copied()
    }
}
