//! Station keeping (`WaveGliderStation-v0`; on the fast physics `WaveGliderStation-v1`;
//! docs/tasks.md): holding station near a point in an irregular sea with a current. The
//! reward is minus the distance from the station in station radii per second, less the
//! priced electrical energy. The first id (a weak current, up to 0.1 m/s) reports the mean
//! distance as its main metric; the fast id (currents up to 0.25 m/s, near the glider's own
//! speed) the episode return.

use waveglider_sim::ConfigError;

use crate::body::Body;
use crate::config::{EnvConfig, RudderMode, VehicleConfig, check};
use crate::core::{EnvCore, StepStart};
use crate::draw::Episode;
use crate::episode::Termination;
use crate::info::{DISTANCE, ELAPSED, ENERGY, InfoField, PROGRESS};
use crate::tasks::sea::{self, SeaTask};
use crate::tasks::{Metric, Outcome, Release};

/// The station-keeping task.
#[derive(Debug, Clone, Copy)]
pub struct Station {
    release: Release,
}

/// `WaveGliderStation-v0`.
pub const V0: Station = Station {
    release: Release::First,
};

/// `WaveGliderStation-v1`.
pub const V1: Station = Station {
    release: Release::Fast,
};

const INFO: [InfoField; 4] = [PROGRESS, ENERGY, ELAPSED, DISTANCE];

impl<B: Body> SeaTask<B> for Station {
    fn name(&self) -> &'static str {
        self.release.pick("StationV0", "StationV1")
    }

    fn own_arguments(&self) -> &'static [&'static str] {
        &["station_radius_m"]
    }

    fn defaults<V: VehicleConfig>(&self, base: EnvConfig<V>) -> EnvConfig<V> {
        EnvConfig {
            rudder: RudderMode::Action,
            max_episode_steps: 960,
            current_speed_range_m_s: self.release.pick([0.0, 0.1], [0.0, 0.25]),
            ..base
        }
    }

    fn validate_own<V: VehicleConfig>(&self, c: &EnvConfig<V>) -> Result<(), ConfigError> {
        check("station_radius_m", c.station_radius_m, 0.1, 1e4)
    }

    fn has_goal(&self) -> bool {
        true
    }

    fn reward_terms(&self) -> &'static [&'static str] {
        &["reward_distance", "reward_energy"]
    }

    fn info(&self) -> &'static [InfoField] {
        &INFO
    }

    fn metric(&self) -> Metric {
        self.release.metric(Metric {
            name: "mean distance from the station (m)",
            lower_is_better: true,
        })
    }

    /// The station at the start point (no draws); the start heading is upwave.
    fn draw_goals(&self, _core: &mut EnvCore<B>, e: &mut Episode) -> f64 {
        e.waypoint_count = 1;
        sea::upwave(e)
    }

    #[inline]
    fn outcome(
        &self,
        core: &mut EnvCore<B>,
        start: &StepStart,
        _termination: &mut Termination,
    ) -> Outcome {
        let energy_j = sea::energy(core, start);
        let energy_term = -(core.config.energy_weight * energy_j);
        let distance_after = core.goal_distance();
        let distance_term = -(core.period() * distance_after / core.config.station_radius_m);
        let terms = [distance_term, energy_term, 0.0];
        Outcome {
            reward: terms[..2].iter().sum(),
            progress_m: start.distance_before - distance_after,
            energy_j,
            terms,
            distance_m: distance_after,
        }
    }
}
