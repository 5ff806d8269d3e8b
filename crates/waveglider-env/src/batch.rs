//! N independent environments stepped in parallel (rayon) over contiguous buffers.
//!
//! Each env owns its RNG, so results are bitwise identical for any thread count and any way
//! of splitting the batch. Autoreset happens here, in Rust:
//! - `NextStep` (Gymnasium's default): the step after an episode ends resets that env; its
//!   action is ignored, its reward is 0 and both flags are false.
//! - `SameStep`: an env whose episode ends is reset in the same step; the returned observation
//!   is the new episode's first, and the last one of the ended episode is kept in
//!   [`Batch::final_observations`] with [`Slot::has_final`] set.

use std::sync::Arc;

use rayon::prelude::*;

use crate::action;
use crate::config::EnvConfig;
use crate::env::{Env, ResetOptions, StepInfo};
use crate::error::EnvError;
use crate::observation::OBS_DIM;

/// Most environments in one batch.
pub const MAX_ENVS: usize = 1 << 20;

/// When a finished env is reset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AutoresetMode {
    /// On the next step (Gymnasium's default).
    #[default]
    NextStep,
    /// In the step that ended the episode.
    SameStep,
}

/// Per-env outputs of the last batch step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Slot {
    /// The step's result.
    pub info: StepInfo,
    /// `SameStep`: the env was reset in this step; its final observation is kept.
    pub has_final: bool,
    /// `NextStep`: this step was the reset of an env whose episode had ended.
    pub was_reset: bool,
}

/// A batch of environments.
pub struct Batch {
    envs: Vec<Env>,
    pool: rayon::ThreadPool,
    observations: Vec<f32>,
    final_observations: Vec<f32>,
    slots: Vec<Slot>,
    mode: AutoresetMode,
    action_dim: usize,
    min_chunk: usize,
}

impl Batch {
    /// `num_envs` environments of `config`, stepped on `num_threads` threads (0: rayon's
    /// default, one per core). Until seeded, env i draws from the stream of seed i.
    pub fn new(
        config: EnvConfig,
        num_envs: usize,
        num_threads: usize,
        mode: AutoresetMode,
    ) -> Result<Self, EnvError> {
        if !(1..=MAX_ENVS).contains(&num_envs) {
            return Err(EnvError::InvalidState(format!(
                "num_envs must be in [1, {MAX_ENVS}], got {num_envs}"
            )));
        }
        let config = Arc::new(config);
        let envs = (0..num_envs)
            .map(|i| {
                let mut env = Env::new(Arc::clone(&config))?;
                env.seed(i as u64);
                Ok(env)
            })
            .collect::<Result<Vec<_>, EnvError>>()?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(num_threads)
            .build()
            .map_err(|e| EnvError::InvalidState(format!("cannot start threads: {e}")))?;
        let threads = pool.current_num_threads().max(1);
        Ok(Batch {
            action_dim: config.action_dim(),
            min_chunk: (num_envs / (4 * threads)).max(1),
            observations: vec![0.0; num_envs * OBS_DIM],
            final_observations: vec![0.0; num_envs * OBS_DIM],
            slots: vec![Slot::default(); num_envs],
            envs,
            pool,
            mode,
        })
    }

    /// Number of environments.
    pub fn len(&self) -> usize {
        self.envs.len()
    }

    /// Always false (a batch has at least one env).
    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    /// Threads in the pool.
    pub fn num_threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// The autoreset mode.
    pub fn mode(&self) -> AutoresetMode {
        self.mode
    }

    /// Action length per env.
    pub fn action_dim(&self) -> usize {
        self.action_dim
    }

    /// The envs.
    pub fn envs(&self) -> &[Env] {
        &self.envs
    }

    /// Observations, N × [`OBS_DIM`], row-major.
    pub fn observations(&self) -> &[f32] {
        &self.observations
    }

    /// Final observations of episodes that ended in the last `SameStep` step (rows with
    /// `has_final`; other rows are stale).
    pub fn final_observations(&self) -> &[f32] {
        &self.final_observations
    }

    /// Per-env results of the last step.
    pub fn slots(&self) -> &[Slot] {
        &self.slots
    }

    /// Resets the envs selected by `mask` (all when None). With a seed, env i is seeded with
    /// `seed + i` (wrapping), Gymnasium's convention.
    pub fn reset(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
        mask: Option<&[bool]>,
    ) -> Result<(), EnvError> {
        if let Some(m) = mask
            && m.len() != self.envs.len()
        {
            return Err(EnvError::InvalidState(format!(
                "reset_mask must have shape ({},), got ({},)",
                self.envs.len(),
                m.len()
            )));
        }
        let chunk = self.min_chunk;
        let (envs, obs, slots) = (&mut self.envs, &mut self.observations, &mut self.slots);
        self.pool.install(|| {
            envs.par_iter_mut()
                .zip(obs.par_chunks_mut(OBS_DIM))
                .zip(slots.par_iter_mut())
                .enumerate()
                .with_min_len(chunk)
                .try_for_each(|(i, ((env, o), slot))| {
                    if mask.is_some_and(|m| !m[i]) {
                        return Ok(());
                    }
                    *slot = Slot::default();
                    env.reset(seed.map(|s| s.wrapping_add(i as u64)), options, o)
                })
        })
    }

    /// Steps every env with its row of `actions` (N × action_dim, row-major, float32).
    /// All actions are checked first: a bad one is an error and nothing moves. The
    /// observations land in [`Batch::observations`].
    pub fn step(&mut self, actions: &[f32]) -> Result<(), EnvError> {
        let mut observations = std::mem::take(&mut self.observations);
        let result = self.step_into(actions, &mut observations);
        self.observations = observations;
        result
    }

    /// [`Batch::step`], writing the observations (N × [`OBS_DIM`], row-major) into the
    /// caller's buffer instead of the batch's own: the worker threads write each env's row
    /// straight into it (e.g. a numpy array's memory), and [`Batch::observations`] is left as
    /// it was. On an error nothing moves and `observations` is untouched.
    pub fn step_into(&mut self, actions: &[f32], observations: &mut [f32]) -> Result<(), EnvError> {
        let n = self.envs.len();
        if observations.len() != n * OBS_DIM {
            return Err(EnvError::InvalidState(format!(
                "the observation buffer must hold {} values ({n} × {OBS_DIM}), got {}",
                n * OBS_DIM,
                observations.len()
            )));
        }
        let a = self.action_dim;
        if actions.len() != n * a {
            return Err(EnvError::ActionShape {
                expected: n * a,
                got: actions.len(),
            });
        }
        action::validate(actions, n * a, 0)?;
        let next_step = self.mode == AutoresetMode::NextStep;
        let unready = self
            .envs
            .iter()
            .zip(&self.slots)
            .any(|(e, s)| !(e.is_ready() || next_step && ended(s)));
        if unready {
            return Err(EnvError::NotReset);
        }
        let (mode, chunk) = (self.mode, self.min_chunk);
        let (envs, obs, fin, slots) = (
            &mut self.envs,
            observations,
            &mut self.final_observations,
            &mut self.slots,
        );
        self.pool.install(|| {
            envs.par_iter_mut()
                .zip(obs.par_chunks_mut(OBS_DIM))
                .zip(fin.par_chunks_mut(OBS_DIM))
                .zip(slots.par_iter_mut())
                .zip(actions.par_chunks(a))
                .with_min_len(chunk)
                .for_each(|((((env, o), f), slot), act)| {
                    step_one(env, mode, act, o, f, slot);
                })
        });
        Ok(())
    }
}

fn ended(slot: &Slot) -> bool {
    slot.info.terminated || slot.info.truncated
}

/// One env's step with autoreset.
#[inline]
fn step_one(
    env: &mut Env,
    mode: AutoresetMode,
    action: &[f32],
    obs: &mut [f32],
    final_obs: &mut [f32],
    slot: &mut Slot,
) {
    let reset = |env: &mut Env, obs: &mut [f32]| {
        // Options are validated and the sea is within the config's ranges: cannot fail.
        let _ = env.reset(None, &ResetOptions::default(), obs);
    };
    match mode {
        AutoresetMode::NextStep if !env.is_ready() => {
            reset(env, obs);
            *slot = Slot {
                was_reset: true,
                ..Slot::default()
            };
        }
        AutoresetMode::NextStep => {
            *slot = Slot {
                info: env.step_validated(action, obs),
                ..Slot::default()
            };
        }
        AutoresetMode::SameStep => {
            let info = env.step_validated(action, obs);
            let done = info.terminated || info.truncated;
            if done {
                final_obs.copy_from_slice(obs);
                reset(env, obs);
            }
            *slot = Slot {
                info,
                has_final: done,
                was_reset: false,
            };
        }
    }
}
