//! `cosim`: a co-simulation engine for FMI 2.0 Co-Simulation FMUs. It knows FMI, SSP and
//! scheduling, and nothing of what the FMUs compute: a tool built on it brings its own figures as a [`run::Probe`].
//!
//! Layers, each testable alone:
//! - [`scheduler`]: the integer-tick, multi-rate Gauss–Seidel algorithm over the small
//!   [`scheduler::Unit`] trait (tested with mock units);
//! - [`fmi`] and [`fmu_log`]: loading FMUs (unzip, `fmi-schema` model description, `fmi-sys`
//!   bindings), instances freed on drop, each unit's log routed with its instance name;
//! - [`ssp`]: the SSP system description; [`scenario`]: the TOML run settings;
//! - [`system`]: all checks before a run, and the runnable [`system::SystemPlan`];
//! - [`run`]: one run (instances, initialisation, steps, the optional `results.csv`, the
//!   probe's samples), returning a [`run::RunRecord`] and writing nothing it was not asked to.
//!
//! A run is fully determined by its plan (system, parameters, seed) and owns its instances,
//! so many runs can execute in one process, in parallel threads.

// `u64::is_multiple_of` needs Rust 1.87; the workspace's rust-version is 1.80.
#![allow(clippy::manual_is_multiple_of)]

pub mod fmi;
pub mod fmu_log;
pub mod run;
pub mod scenario;
pub mod scheduler;
pub mod ssp;
pub mod system;

/// Everything that can stop a run before or outside the units, each with a message that
/// names the problem.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{0}")]
    Ssp(#[from] ssp::SspError),
    #[error("{0}")]
    Fmu(#[from] fmi::FmuError),
    #[error("{0}")]
    Config(#[from] system::ConfigError),
    #[error("{0}")]
    Scenario(#[from] scenario::ScenarioError),
    #[error("{0}")]
    Run(String),
    #[error("{0}")]
    Io(String),
}
