//! Monte Carlo campaigns: the campaign file (which quantities are dispersed, how, within which
//! bounds), the inputs of case i drawn from its own random streams, and the case applied to
//! the shared plan.
//!
//! - `file.rs`: the TOML campaign format and its checks ([`Campaign::parse`]);
//! - `streams.rs`: the random streams and their samplers ([`Stream`]);
//! - `rotation.rs`: quaternions and DCMs ([`dcm_of_quaternion`], [`quaternion_of_dcm`]);
//! - `draws.rs`: the distributions ([`Dispersions`]) and their draws;
//! - `case.rs`: the [`Nominal`] values, the [`CaseInputs`] of case i ([`Campaign::case`]) and
//!   the case applied to the shared plan ([`Campaign::apply`]).
//!
//! # Determinism
//! Case i is a pure function of (campaign seed, i): each dispersed quantity draws from its own
//! ChaCha20 stream whose 256-bit key is the campaign seed (8 bytes, little endian) followed by
//! the quantity's name (zero padded), with the 64-bit stream number i and the word position 0.
//! Nothing is shared between cases or between quantities, so the order in which cases run,
//! the number of threads, the sharding and the machine do not matter; adding a dispersion
//! does not change the others. The samplers use only IEEE-754 operations that are exactly
//! rounded everywhere (+, −, ×, ÷, √): uniform values from the top 53 bits of a 64-bit word,
//! directions and rotations by Marsaglia's (1972) rejection methods on the unit disc (no
//! sin/cos), integers by rejection (no modulo bias). Only `distribution = "normal"` (ln) and a
//! nonzero `axes_max_deg` (sin, cos) call the platform's libm.
//!
//! # Quaternions
//! Every quaternion here is scalar-last, `[x, y, z, w]`, with `A(q ⊗ p) = A(q) A(p)`, the
//! project's convention (README "Conventions", `adcs_core::quaternion`). The files keep their
//! order: campaign.csv has the columns `q0_s, q0_x, q0_y, q0_z` and runs.jsonl / case.json
//! write `q0_bn` as `[w, x, y, z]` (see [`CaseInputs::q0_bn`]).

mod case;
mod draws;
mod file;
mod rotation;
mod streams;

pub use case::{plan_value, CaseInputs, Nominal};
pub use draws::{
    physical_moments, AttitudeDist, Dispersions, InertiaDist, Knowledge, LimitDist, ScalarDist, SeedDist, VectorDist,
    QUANTITIES,
};
pub use file::DEFAULT_CAMPAIGN;
pub use rotation::{dcm_of_quaternion, quaternion_of_dcm};
pub use streams::Stream;

use cosim::system;
use std::path::PathBuf;

/// A campaign file that cannot be used, with the reason.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CampaignError(pub String);

impl std::fmt::Display for CampaignError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CampaignError {}

impl From<CampaignError> for crate::Error {
    fn from(e: CampaignError) -> Self {
        crate::Error::Config(system::ConfigError(e.0))
    }
}

fn err<T>(m: impl Into<String>) -> Result<T, CampaignError> {
    Err(CampaignError(m.into()))
}

/// A campaign: the mission it disperses and how.
#[derive(Clone, Debug)]
pub struct Campaign {
    pub name: String,
    pub description: String,
    pub seed: u64,
    /// The default number of runs (`--runs` overrides it).
    pub runs: Option<u64>,
    /// The system (None: the embedded default system).
    pub system: Option<PathBuf>,
    /// The scenario (None: the embedded default scenario).
    pub scenario: Option<PathBuf>,
    pub stop_time_s: Option<f64>,
    pub settling_time_s: Option<f64>,
    pub dispersions: Dispersions,
    /// The campaign file's text, and where it came from (for messages).
    pub text: String,
    pub label: String,
}
