//! Upwave transit (`WaveGlider-v1`, `WaveGliderWings-v1`; on the fast physics `WaveGlider-v2`,
//! `WaveGliderWings-v2`; docs/tasks.md): the `stabilised` vehicle (rudder and fin) making way
//! against the mean waves of an irregular, directional sea with a current, the autopilot
//! holding the course by default. The reward is the distance made good along the course
//! (−x, m) less the priced electrical energy. The first ids' main metric is the mean speed
//! made good (it leaves the energy out); the fast ids' is the episode return.

use waveglider_sim::ConfigError;

use crate::body::Body;
use crate::config::{EnvConfig, RudderMode, VehicleConfig};
use crate::core::{EnvCore, StepStart};
use crate::draw::Episode;
use crate::episode::Termination;
use crate::info::{ELAPSED, ENERGY, InfoField, PROGRESS};
use crate::tasks::sea::{self, SeaTask};
use crate::tasks::{Metric, Outcome, Release};

/// The transit task.
#[derive(Debug, Clone, Copy)]
pub struct Transit {
    release: Release,
}

/// `WaveGlider-v1`, `WaveGliderWings-v1`.
pub const V1: Transit = Transit {
    release: Release::First,
};

/// `WaveGlider-v2`, `WaveGliderWings-v2`.
pub const V2: Transit = Transit {
    release: Release::Fast,
};

const INFO: [InfoField; 3] = [PROGRESS, ENERGY, ELAPSED];

impl<B: Body> SeaTask<B> for Transit {
    fn name(&self) -> &'static str {
        self.release.pick("TransitV1", "TransitV2")
    }

    fn own_arguments(&self) -> &'static [&'static str] {
        &[]
    }

    fn defaults<V: VehicleConfig>(&self, base: EnvConfig<V>) -> EnvConfig<V> {
        EnvConfig {
            rudder: RudderMode::Autopilot,
            ..base
        }
    }

    fn validate_own<V: VehicleConfig>(&self, _config: &EnvConfig<V>) -> Result<(), ConfigError> {
        Ok(())
    }

    fn has_goal(&self) -> bool {
        false
    }

    fn reward_terms(&self) -> &'static [&'static str] {
        &["reward_progress", "reward_energy"]
    }

    fn info(&self) -> &'static [InfoField] {
        &INFO
    }

    fn metric(&self) -> Metric {
        self.release.metric(Metric {
            name: "mean speed made good (m/s)",
            lower_is_better: false,
        })
    }

    /// No goals; the start heading is −x, against the mean waves of the task's frame.
    fn draw_goals(&self, _core: &mut EnvCore<B>, _episode: &mut Episode) -> f64 {
        std::f64::consts::PI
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
        // Made good along the course (−x, against the mean waves' frame).
        let progress = -(core.sim.position().x - start.position.x);
        let terms = [progress, energy_term, 0.0];
        Outcome {
            reward: terms[..2].iter().sum(),
            progress_m: progress,
            energy_j,
            terms,
            distance_m: core.goal_distance(),
        }
    }
}
