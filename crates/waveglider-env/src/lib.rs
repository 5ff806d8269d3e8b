//! # waveglider-env
//!
//! The WaveGlider reinforcement-learning tasks on top of `waveglider-sim`: the tasks, one
//! file each behind the [`tasks::Task`] trait ([`tasks`]), over any vehicle behind the
//! [`body::Body`] trait ([`body`]), and what they share: the action
//! map ([`action`]), the observations ([`observation`], [`sensed`]), the episode end
//! ([`episode`]), the draws ([`draw`]) and the step info ([`info`]); one seeded environment
//! running any task ([`env::Env`]) and a rayon batch with autoreset ([`batch::Batch`]); a
//! trained policy's network evaluated in a fixed order ([`mlp`]).
//!
//! ```
//! use std::sync::Arc;
//! use waveglider_env::{EnvConfig, env::{Env, ResetOptions}, observation::OBS_DIM};
//! let mut env = Env::new(Arc::new(EnvConfig::default())).unwrap();
//! let mut obs = [0.0f32; OBS_DIM];
//! env.reset(Some(7), &ResetOptions::default(), &mut obs).unwrap();
//! let info = env.step(&[-0.4, -0.4, -1.0], &mut obs).unwrap();
//! assert!(info.reward.is_finite());
//! ```

pub mod action;
pub mod batch;
pub mod body;
pub mod config;
pub mod core;
pub mod draw;
pub mod env;
pub mod episode;
pub mod error;
pub mod info;
pub mod mlp;
pub mod observation;
pub mod rng;
pub mod sensed;
pub mod tasks;
pub mod tethered;

pub use config::EnvConfig;
pub use error::EnvError;
