//! N independent environments stepped in parallel (rayon) over contiguous buffers.
//!
//! Each env owns its RNG, so results are bitwise identical for any thread count and any way
//! of splitting the batch. Autoreset happens here, in Rust:
//! - `NextStep` (Gymnasium's default): the step after an episode ends resets that env; its
//!   action is ignored, its reward is 0 and both flags are false.
//! - `SameStep`: an env whose episode ends is reset in the same step; the returned observation
//!   is the new episode's first, and the last one of the ended episode is kept in
//!   [`Batch::final_observations`] with [`Slot::has_final`] set.
//!
//! The physics of each step runs on the [`Kernel`] chosen: `Auto` (the default) steps the
//! envs four at a time in SIMD lanes (`waveglider_sim::simd`), `Scalar` one by one. Both
//! give the same bits for every env; an env whose episode ends, is reset or diverges simply
//! leaves its lane for that step.

use std::sync::Arc;

use rayon::prelude::*;

use crate::body::ConfigOf;
use crate::config::EnvConfig;
use waveglider_sim::simd::kernel;

use crate::env::{Env, EnvState, Pending, ResetOptions, StepInfo};
use crate::error::EnvError;
use crate::sensed::MAX_OBS_DIM;
use crate::tasks::Registered;
use waveglider_sim::Simulator;

/// Most environments in one batch. Each env takes about [`Batch::bytes_per_env`] bytes; a
/// batch whose memory cannot be reserved is an [`EnvError::OutOfMemory`], never an abort.
pub const MAX_ENVS: usize = 1 << 20;

/// Physics steps per thread between two calls of the interrupt check of
/// [`Batch::step_into_interruptible`] (about 12 ms of work; 64 env steps of the default task),
/// or one env step per thread when an env step is longer.
pub const INTERRUPT_CHUNK_PHYSICS_STEPS: usize = 8000;

/// Envs per thread reset between two calls of the interrupt check of
/// [`Batch::reset_interruptible`] (a few milliseconds of work).
pub const RESET_CHUNK_ENVS_PER_THREAD: usize = 4096;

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

/// How a batch steps the physics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Kernel {
    /// Four envs per SIMD pack, on the best instruction set of this CPU
    /// ([`waveglider_sim::simd::kernel::selected`]).
    #[default]
    Auto,
    /// One env at a time.
    Scalar,
}

impl Kernel {
    /// Every kernel's name, as the Python package spells it.
    pub const NAMES: [&'static str; 2] = ["auto", "scalar"];

    /// The kernel called `name`.
    pub fn from_name(name: &str) -> Option<Kernel> {
        match name {
            "auto" => Some(Kernel::Auto),
            "scalar" => Some(Kernel::Scalar),
            _ => None,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Auto => "auto",
            Kernel::Scalar => "scalar",
        }
    }

    /// What it runs on this machine: `"scalar"`, or the lane kernel's instruction set with
    /// its width (`"avx2 x4"`, `"portable x4"`).
    pub fn resolved(self) -> String {
        match self {
            Kernel::Scalar => "scalar".into(),
            Kernel::Auto => format!("{} x{}", kernel::selected().name(), kernel::LANES),
        }
    }
}

/// A batch of environments of the vehicle `B`.
pub struct Batch<B: Registered = Simulator> {
    envs: Vec<Env<B>>,
    kernel: Kernel,
    pool: rayon::ThreadPool,
    observations: Vec<f32>,
    final_observations: Vec<f32>,
    slots: Vec<Slot>,
    mode: AutoresetMode,
    obs_dim: usize,
    action_dim: usize,
    min_chunk: usize,
    /// What an interrupted step restores: each env's state, observation rows and slot from
    /// before the step (reserved once, refilled chunk by chunk).
    saved_states: Vec<EnvState<B::State>>,
    saved_observations: Vec<f32>,
    saved_final: Vec<f32>,
    saved_slots: Vec<Slot>,
}

/// A vector of `n` copies of `value`, or [`EnvError::OutOfMemory`] naming `what` and the size.
fn try_filled<T: Clone>(
    value: T,
    n: usize,
    envs: usize,
    what: &'static str,
    per_env: usize,
) -> Result<Vec<T>, EnvError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| EnvError::OutOfMemory {
        what,
        count: envs,
        bytes: n.saturating_mul(std::mem::size_of::<T>()),
        per_env,
        max_envs: MAX_ENVS,
    })?;
    v.resize(n, value);
    Ok(v)
}

impl Batch {
    /// `num_envs` environments of the paper vehicle's `config`: [`Batch::build`] for
    /// [`Simulator`].
    pub fn new(
        config: EnvConfig,
        num_envs: usize,
        num_threads: usize,
        mode: AutoresetMode,
    ) -> Result<Self, EnvError> {
        Self::build(config, num_envs, num_threads, mode)
    }
}

impl<B: Registered> Batch<B> {
    /// `num_envs` environments of vehicle `B`'s `config`, stepped on `num_threads` threads
    /// (0: rayon's default, one per core). Until seeded, env i draws from the stream of
    /// seed i.
    pub fn build(
        config: ConfigOf<B>,
        num_envs: usize,
        num_threads: usize,
        mode: AutoresetMode,
    ) -> Result<Self, EnvError> {
        if !(1..=MAX_ENVS).contains(&num_envs) {
            return Err(EnvError::InvalidState(format!(
                "num_envs must be in [1, {MAX_ENVS}] (2^20), got {num_envs}"
            )));
        }
        let config = Arc::new(config);
        // One env built and validated, the others copies of it reseeded: the same envs as
        // building each, without parsing the foil tables N times.
        let per_env = Self::bytes_per_env();
        let mut first = Env::<B>::build(Arc::clone(&config))?;
        first.seed(0);
        let mut envs = try_filled(first, num_envs, num_envs, "environments", per_env)?;
        for (i, env) in envs.iter_mut().enumerate() {
            env.seed(i as u64);
        }
        let obs_dim = envs[0].obs_dim();
        let saved_states = try_filled(
            envs[0].state(),
            num_envs,
            num_envs,
            "environment snapshots",
            per_env,
        )?;
        let observations = try_filled(
            0.0f32,
            num_envs * obs_dim,
            num_envs,
            "observations",
            per_env,
        )?;
        let final_observations = try_filled(
            0.0f32,
            num_envs * obs_dim,
            num_envs,
            "final observations",
            per_env,
        )?;
        let saved_observations = try_filled(
            0.0f32,
            num_envs * obs_dim,
            num_envs,
            "observation snapshots",
            per_env,
        )?;
        let saved_final = try_filled(
            0.0f32,
            num_envs * obs_dim,
            num_envs,
            "observation snapshots",
            per_env,
        )?;
        let slots = try_filled(Slot::default(), num_envs, num_envs, "step results", per_env)?;
        let saved_slots = try_filled(Slot::default(), num_envs, num_envs, "step results", per_env)?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(num_threads)
            .build()
            .map_err(|e| EnvError::InvalidState(format!("cannot start threads: {e}")))?;
        let threads = pool.current_num_threads().max(1);
        Ok(Batch {
            kernel: Kernel::Auto,
            obs_dim,
            action_dim: envs[0].action_dim(),
            min_chunk: (num_envs / (4 * threads)).max(1),
            observations,
            final_observations,
            slots,
            envs,
            pool,
            mode,
            saved_states,
            saved_observations,
            saved_final,
            saved_slots,
        })
    }

    /// The kernel the physics runs on.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// What the kernel runs on this machine for these envs: [`Kernel::resolved`], or
    /// `"scalar"` where their simulators do not step in packs ([`crate::body::Body::packs`]: a vehicle
    /// without a lane kernel, a tethered glider reading the water at every point).
    pub fn kernel_resolved(&self) -> String {
        if self.envs.first().is_some_and(|e| e.simulator().packs()) {
            self.kernel.resolved()
        } else {
            Kernel::Scalar.resolved()
        }
    }

    /// Chooses the kernel (results are the same bits on either).
    pub fn set_kernel(&mut self, kernel: Kernel) {
        self.kernel = kernel;
    }

    /// Bytes a batch reserves per env (the env, its observation rows, results and the
    /// snapshots an interrupted step restores), for the documented memory use.
    pub fn bytes_per_env() -> usize {
        std::mem::size_of::<Env<B>>()
            + std::mem::size_of::<EnvState<B::State>>()
            + 2 * std::mem::size_of::<Slot>()
            + 4 * MAX_OBS_DIM * std::mem::size_of::<f32>()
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

    /// Observation length per env.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Action length per env.
    pub fn action_dim(&self) -> usize {
        self.action_dim
    }

    /// The envs.
    pub fn envs(&self) -> &[Env<B>] {
        &self.envs
    }

    /// Restores env `index` from a state it (or an env of the same configuration) had, and
    /// writes its observation row. An env between episodes comes back waiting for its
    /// autoreset (`NextStep`: its next step resets it).
    pub fn set_env_state(
        &mut self,
        index: usize,
        state: &EnvState<B::State>,
    ) -> Result<(), EnvError> {
        let n = self.envs.len();
        if index >= n {
            return Err(EnvError::InvalidState(format!(
                "env index must be in [0, {n}), got {index}"
            )));
        }
        self.envs[index].set_state(state)?;
        let d = self.obs_dim;
        let (env, row) = (
            &mut self.envs[index],
            &mut self.observations[index * d..(index + 1) * d],
        );
        env.observe(row);
        self.slots[index] = Slot {
            info: StepInfo {
                truncated: !state.ready,
                ..StepInfo::default()
            },
            ..Slot::default()
        };
        Ok(())
    }

    /// Puts `state` (an env's [`Env::state`], of this batch or of another batch of the same
    /// configuration) into every env of `lanes`, and writes their observation rows: the
    /// planner's copy of one env into the lanes that roll its candidates out. The state is
    /// checked once, as [`Batch::set_env_state`] checks it; the other lanes take it as it is.
    /// Bitwise the same as [`Batch::set_env_state`] on each lane. A bad lane index or state
    /// is an error and nothing changes.
    pub fn load_state(
        &mut self,
        state: &EnvState<B::State>,
        lanes: &[usize],
    ) -> Result<(), EnvError> {
        let n = self.envs.len();
        if let Some(bad) = lanes.iter().find(|&&l| l >= n) {
            return Err(EnvError::InvalidState(format!(
                "lanes must be env indices in [0, {n}), got {bad}"
            )));
        }
        let Some((&first, rest)) = lanes.split_first() else {
            return Ok(());
        };
        self.set_env_state(first, state)?;
        let d = self.obs_dim;
        for &lane in rest {
            let env = &mut self.envs[lane];
            env.restore(state);
            env.observe(&mut self.observations[lane * d..(lane + 1) * d]);
            self.slots[lane] = self.slots[first];
        }
        Ok(())
    }

    /// Steps every env `horizon` times with its own action sequence, the planner's rollout of
    /// N candidates in one call: `actions` is N × `horizon` × action_dim, row-major (env i's
    /// step t is row i·horizon + t). Into `returns` goes each env's sum of rewards up to and
    /// including the step that ended its episode, into `steps` the steps counted (`horizon`
    /// when it did not end), into `ended` whether it ended. The steps are the batch's own
    /// ([`Batch::step`], every kernel, bitwise): an env past its end goes on with its
    /// autoreset, uncounted. Actions are checked first; `stop` is asked between steps, and
    /// when it says so the rollout ends with [`EnvError::Interrupted`], the envs where it
    /// left them.
    pub fn rollout(
        &mut self,
        actions: &[f32],
        horizon: usize,
        returns: &mut [f64],
        steps: &mut [u32],
        ended: &mut [bool],
        stop: &mut dyn FnMut() -> bool,
    ) -> Result<(), EnvError> {
        let (n, a) = (self.envs.len(), self.action_dim);
        if horizon == 0 || actions.len() != n * horizon * a {
            return Err(EnvError::InvalidState(format!(
                "actions must hold num_envs × horizon × action_dim = {n} × {horizon} × {a} values \
                 with horizon ≥ 1, got {}",
                actions.len()
            )));
        }
        if returns.len() != n || steps.len() != n || ended.len() != n {
            return Err(EnvError::InvalidState(format!(
                "returns, steps and ended must hold {n} values each"
            )));
        }
        if let Some(i) = actions.iter().position(|v| !v.is_finite()) {
            let row = i / a;
            return Err(EnvError::NonFiniteBatchAction {
                env: row / horizon,
                component: i % a,
                value: actions[i],
            });
        }
        returns.fill(0.0);
        steps.fill(0);
        ended.fill(false);
        let mut step_actions = vec![0.0f32; n * a];
        for t in 0..horizon {
            for (i, row) in step_actions.chunks_exact_mut(a).enumerate() {
                let at = (i * horizon + t) * a;
                row.copy_from_slice(&actions[at..at + a]);
            }
            self.step(&step_actions)?;
            for (i, slot) in self.slots.iter().enumerate() {
                if ended[i] || slot.was_reset {
                    continue;
                }
                returns[i] += slot.info.reward;
                steps[i] += 1;
                ended[i] = ended_slot(slot, self.mode);
            }
            if t + 1 < horizon && stop() {
                return Err(EnvError::Interrupted);
            }
        }
        Ok(())
    }

    /// Observations, N × [`Batch::obs_dim`], row-major.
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
        self.check_mask(mask)?;
        let mut observations = std::mem::take(&mut self.observations);
        let result = self.reset_range(0..self.envs.len(), seed, options, mask, &mut observations);
        self.observations = observations;
        result
    }

    /// [`Batch::reset`] in chunks of [`RESET_CHUNK_ENVS_PER_THREAD`] envs per thread,
    /// calling `stop` between chunks. When it returns true (or a reset fails) every env is put
    /// back as it was and [`EnvError::Interrupted`] (or the error) is returned. A completed
    /// reset is bitwise [`Batch::reset`].
    pub fn reset_interruptible(
        &mut self,
        seed: Option<u64>,
        options: &ResetOptions,
        mask: Option<&[bool]>,
        stop: &mut dyn FnMut() -> bool,
    ) -> Result<(), EnvError> {
        self.check_mask(mask)?;
        let n = self.envs.len();
        let chunk = RESET_CHUNK_ENVS_PER_THREAD * self.num_threads().max(1);
        if chunk >= n {
            return self.reset(seed, options, mask);
        }
        let mut observations = std::mem::take(&mut self.observations);
        let mut start = 0;
        let mut result = Ok(());
        while start < n {
            let end = (start + chunk).min(n);
            self.save(start..end, &observations);
            if let Err(e) = self.reset_range(start..end, seed, options, mask, &mut observations) {
                self.restore(0..end, &mut observations);
                result = Err(e);
                break;
            }
            start = end;
            if start < n && stop() {
                self.restore(0..start, &mut observations);
                result = Err(EnvError::Interrupted);
                break;
            }
        }
        self.observations = observations;
        result
    }

    fn check_mask(&self, mask: Option<&[bool]>) -> Result<(), EnvError> {
        match mask {
            Some(m) if m.len() != self.envs.len() => Err(EnvError::InvalidState(format!(
                "reset_mask must have shape ({},), got ({},)",
                self.envs.len(),
                m.len()
            ))),
            _ => Ok(()),
        }
    }

    /// Resets the envs of `range` (those the mask selects) into `observations` (all rows).
    fn reset_range(
        &mut self,
        range: std::ops::Range<usize>,
        seed: Option<u64>,
        options: &ResetOptions,
        mask: Option<&[bool]>,
        observations: &mut [f32],
    ) -> Result<(), EnvError> {
        let chunk = self.min_chunk;
        let d = self.obs_dim;
        let offset = range.start;
        let rows = range.start * d..range.end * d;
        let (envs, obs, slots) = (
            &mut self.envs[range.clone()],
            &mut observations[rows],
            &mut self.slots[range],
        );
        self.pool.install(|| {
            envs.par_iter_mut()
                .zip(obs.par_chunks_mut(d))
                .zip(slots.par_iter_mut())
                .enumerate()
                .with_min_len(chunk)
                .try_for_each(|(k, ((env, o), slot))| {
                    let i = offset + k;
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

    /// [`Batch::step`] in chunks, calling `stop` between them: see
    /// [`Batch::step_into_interruptible`].
    pub fn step_interruptible(
        &mut self,
        actions: &[f32],
        stop: &mut dyn FnMut() -> bool,
    ) -> Result<(), EnvError> {
        let mut observations = std::mem::take(&mut self.observations);
        let result = self.step_into_interruptible(actions, &mut observations, stop);
        self.observations = observations;
        result
    }

    /// [`Batch::step`], writing the observations (N × [`Batch::obs_dim`], row-major) into the
    /// caller's buffer instead of the batch's own: the worker threads write each env's row
    /// straight into it (e.g. a numpy array's memory), and [`Batch::observations`] is left as
    /// it was. On an error nothing moves and `observations` is untouched.
    pub fn step_into(&mut self, actions: &[f32], observations: &mut [f32]) -> Result<(), EnvError> {
        self.step_chunked(actions, observations, self.envs.len(), &mut || false)
    }

    /// [`Batch::step_into`] in chunks of [`Batch::interrupt_chunk_envs`] envs, calling
    /// `stop` between chunks. When it returns true the step is undone (every
    /// env, observation row and result back to what it was before the call) and
    /// [`EnvError::Interrupted`] is returned. The results of a completed step are bitwise
    /// those of [`Batch::step_into`].
    pub fn step_into_interruptible(
        &mut self,
        actions: &[f32],
        observations: &mut [f32],
        stop: &mut dyn FnMut() -> bool,
    ) -> Result<(), EnvError> {
        let chunk = self.interrupt_chunk_envs();
        self.step_chunked(actions, observations, chunk, stop)
    }

    /// Envs stepped between two interrupt checks: [`INTERRUPT_CHUNK_PHYSICS_STEPS`] of physics
    /// per thread, at least one env per thread.
    pub fn interrupt_chunk_envs(&self) -> usize {
        let substeps = self.envs[0].config().substeps().max(1);
        (INTERRUPT_CHUNK_PHYSICS_STEPS / substeps).max(1) * self.num_threads().max(1)
    }

    fn step_chunked(
        &mut self,
        actions: &[f32],
        observations: &mut [f32],
        chunk_envs: usize,
        stop: &mut dyn FnMut() -> bool,
    ) -> Result<(), EnvError> {
        let n = self.envs.len();
        let d = self.obs_dim;
        if observations.len() != n * d {
            return Err(EnvError::InvalidState(format!(
                "the observation buffer must hold {} values ({n} × {d}), got {}",
                n * d,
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
        if let Some(i) = actions.iter().position(|v| !v.is_finite()) {
            return Err(EnvError::NonFiniteBatchAction {
                env: i / a,
                component: i % a,
                value: actions[i],
            });
        }
        let next_step = self.mode == AutoresetMode::NextStep;
        let unready = self
            .envs
            .iter()
            .zip(&self.slots)
            .any(|(e, s)| !(e.is_ready() || next_step && ended(s)));
        if unready {
            return Err(EnvError::NotReset);
        }
        let chunk_envs = chunk_envs.clamp(1, n);
        let chunked = chunk_envs < n;
        let mode = self.mode;
        let mut start = 0;
        while start < n {
            let end = (start + chunk_envs).min(n);
            if chunked {
                self.save(start..end, observations);
            }
            let threads = self.pool.current_num_threads().max(1);
            let min_len = if chunked {
                ((end - start) / (4 * threads)).max(1)
            } else {
                self.min_chunk
            };
            let rows = start * d..end * d;
            let (envs, obs, fin, slots) = (
                &mut self.envs[start..end],
                &mut observations[rows.clone()],
                &mut self.final_observations[rows],
                &mut self.slots[start..end],
            );
            let acts = &actions[start * a..end * a];
            let kernel = self.kernel;
            self.pool.install(|| match kernel {
                Kernel::Scalar => envs
                    .par_iter_mut()
                    .zip(obs.par_chunks_mut(d))
                    .zip(fin.par_chunks_mut(d))
                    .zip(slots.par_iter_mut())
                    .zip(acts.par_chunks(a))
                    .with_min_len(min_len)
                    .for_each(|((((env, o), f), slot), act)| {
                        step_one(env, mode, act, o, f, slot);
                    }),
                Kernel::Auto => {
                    const W: usize = kernel::LANES;
                    envs.par_chunks_mut(W)
                        .zip(obs.par_chunks_mut(W * d))
                        .zip(fin.par_chunks_mut(W * d))
                        .zip(slots.par_chunks_mut(W))
                        .zip(acts.par_chunks(W * a))
                        .with_min_len(min_len.div_ceil(W))
                        .for_each(|((((envs, o), f), slots), acts)| {
                            step_pack(envs, mode, acts, o, f, slots, a, d);
                        })
                }
            });
            start = end;
            if start < n && stop() {
                self.restore(0..start, observations);
                return Err(EnvError::Interrupted);
            }
        }
        Ok(())
    }

    /// Keeps what [`Batch::restore`] needs to undo a step of the envs in `range`.
    fn save(&mut self, range: std::ops::Range<usize>, observations: &[f32]) {
        let d = self.obs_dim;
        let rows = range.start * d..range.end * d;
        for i in range.clone() {
            self.saved_states[i] = self.envs[i].state();
        }
        self.saved_slots[range.clone()].copy_from_slice(&self.slots[range]);
        self.saved_observations[rows.clone()].copy_from_slice(&observations[rows.clone()]);
        self.saved_final[rows.clone()].copy_from_slice(&self.final_observations[rows]);
    }

    /// Puts the envs in `range` back as [`Batch::save`] kept them.
    fn restore(&mut self, range: std::ops::Range<usize>, observations: &mut [f32]) {
        let d = self.obs_dim;
        let rows = range.start * d..range.end * d;
        for i in range.clone() {
            self.envs[i].restore(&self.saved_states[i]);
        }
        self.slots[range.clone()].copy_from_slice(&self.saved_slots[range]);
        observations[rows.clone()].copy_from_slice(&self.saved_observations[rows.clone()]);
        self.final_observations[rows.clone()].copy_from_slice(&self.saved_final[rows]);
    }
}

fn ended(slot: &Slot) -> bool {
    slot.info.terminated || slot.info.truncated
}

/// Whether the step of `slot` ended its env's episode (`SameStep`: the env reset in it).
fn ended_slot(slot: &Slot, mode: AutoresetMode) -> bool {
    ended(slot) || mode == AutoresetMode::SameStep && slot.has_final
}

/// Up to [`kernel::LANES`] envs' step with autoreset, their physics in one pack: bitwise
/// [`step_one`] for each env.
#[allow(clippy::too_many_arguments)]
#[inline]
fn step_pack<B: Registered>(
    envs: &mut [Env<B>],
    mode: AutoresetMode,
    actions: &[f32],
    obs: &mut [f32],
    final_obs: &mut [f32],
    slots: &mut [Slot],
    a: usize,
    d: usize,
) {
    const W: usize = kernel::LANES;
    let substeps = envs[0].substeps();
    if envs.len() < 2 || envs.iter().any(|e| e.substeps() != substeps) {
        for (i, env) in envs.iter_mut().enumerate() {
            step_one(
                env,
                mode,
                &actions[i * a..(i + 1) * a],
                &mut obs[i * d..(i + 1) * d],
                &mut final_obs[i * d..(i + 1) * d],
                &mut slots[i],
            );
        }
        return;
    }
    // The first part of each env's step; NextStep resets take no physics.
    let mut pending: [Option<Pending>; W] = [const { None }; W];
    for (i, env) in envs.iter_mut().enumerate() {
        let o = &mut obs[i * d..(i + 1) * d];
        if mode == AutoresetMode::NextStep && !env.is_ready() {
            // Options are validated and the sea is within the config's ranges: cannot fail.
            let _ = env.reset(None, &ResetOptions::default(), o);
            slots[i] = Slot {
                was_reset: true,
                ..Slot::default()
            };
        } else {
            pending[i] = Some(env.begin_step(&actions[i * a..(i + 1) * a]));
        }
    }
    // The physics of every env whose command was accepted, in one pack.
    let mut results: kernel::PackResults = [const { None }; W];
    {
        let mut it = envs.iter_mut();
        let mut sims: [Option<&mut B>; W] = std::array::from_fn(|i| {
            let env = it.next()?;
            let stepping = pending[i].as_ref().is_some_and(|p| p.commanded.is_ok());
            stepping.then(|| env.simulator_mut())
        });
        let stepped = B::step_pack(&mut sims, substeps);
        for (i, r) in stepped.into_iter().enumerate() {
            results[i] = r.or_else(|| pending[i].as_ref().map(|p| p.commanded.clone()));
        }
    }
    // The rest of each step, and SameStep's resets.
    for (i, env) in envs.iter_mut().enumerate() {
        let Some(p) = pending[i].take() else {
            continue;
        };
        let physics = results[i].take().unwrap_or(Ok(()));
        let o = &mut obs[i * d..(i + 1) * d];
        let info = env.finish_step(p, physics, o);
        slots[i] = match mode {
            AutoresetMode::NextStep => Slot {
                info,
                ..Slot::default()
            },
            AutoresetMode::SameStep => {
                let done = info.terminated || info.truncated;
                if done {
                    final_obs[i * d..(i + 1) * d].copy_from_slice(o);
                    let _ = env.reset(None, &ResetOptions::default(), o);
                }
                Slot {
                    info,
                    has_final: done,
                    was_reset: false,
                }
            }
        };
    }
}

/// One env's step with autoreset.
#[inline]
fn step_one<B: Registered>(
    env: &mut Env<B>,
    mode: AutoresetMode,
    action: &[f32],
    obs: &mut [f32],
    final_obs: &mut [f32],
    slot: &mut Slot,
) {
    let reset = |env: &mut Env<B>, obs: &mut [f32]| {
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
