//! `adcs_master`: the ADCS mission tool on top of the [`cosim`] engine: the mission's
//! defaults, its figures, reports and plots, Monte Carlo campaigns.
//!
//! - [`defaults`]: the default system and scenario compiled in, and where their FMUs are;
//! - [`mission`]: which components and variables the figures read (the scenario's
//!   `[metrics]`), the probe that samples them, and one mission run;
//! - [`metrics`]: the mission figures; [`report`] and [`plots`]: the files;
//! - [`campaign`] and [`montecarlo`]: Monte Carlo campaigns (dispersions, parallel runs,
//!   shards and their exact merge).
//!
//! The engine knows nothing of the mission; the commands that need the unit crates
//! themselves (`adcs bench`, `adcs analyze`) are programs of their own (see [`tools`]).

// `u64::is_multiple_of` needs Rust 1.87; the workspace's rust-version is 1.80.
#![allow(clippy::manual_is_multiple_of)]

pub mod campaign;
pub mod cli;
pub mod defaults;
pub mod figures;
pub mod format;
pub mod metrics;
pub mod mission;
pub mod montecarlo;
pub mod plots;
pub mod report;
pub mod tools;

/// The errors of the mission tool are the engine's: each names the problem.
pub use cosim::Error;
