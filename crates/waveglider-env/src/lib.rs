//! # waveglider-env
//!
//! The WaveGlider reinforcement-learning task on top of `waveglider-sim`: the action map
//! ([`action`]), the observation ([`observation`]), reward and episode end ([`episode`]), one
//! seeded environment ([`env::Env`]) and a rayon batch with autoreset ([`batch::Batch`]).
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
pub mod config;
pub mod env;
pub mod episode;
pub mod error;
pub mod observation;
pub mod rng;
pub mod sensed;
pub mod task;

pub use config::EnvConfig;
pub use error::EnvError;
