//! What the commands of `adcs` share: the options that choose a system and a scenario, and
//! the checked mission plan they give.

use crate::defaults;
use crate::mission::MissionPlan;
use crate::Error;
use cosim::scenario::{parse_set, Scenario};
use cosim::ssp;
use cosim::system::{self, BuildOptions};
use std::path::PathBuf;

/// The options that choose the system, the scenario and their overrides.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct SystemArgs {
    /// System description: an .ssd file or an .ssp archive (default: the embedded default system)
    pub system: Option<PathBuf>,
    /// Scenario TOML (default: the embedded 3-orbit mission of MISSION.md)
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Parameter override, component.variable=value (repeatable), e.g. --set plant.orbit_e=0.01
    #[arg(long = "set", value_name = "COMP.VAR=VALUE")]
    pub set: Vec<String>,
    /// Folder holding the FMUs (each component's FMU is DIR/<file name of its source>)
    #[arg(long, value_name = "DIR")]
    pub fmu_dir: Option<PathBuf>,
    /// Stop time [s], overriding the scenario
    #[arg(long, value_name = "SECONDS")]
    pub stop: Option<f64>,
    /// Seed, overriding the scenario (written to every component's Integer parameter `seed`)
    #[arg(long)]
    pub seed: Option<i64>,
}

/// Loads the SSD and the scenario, applies the command line, checks everything.
pub fn plan_of(a: &SystemArgs) -> Result<MissionPlan, Error> {
    let loaded = match &a.system {
        Some(p) => ssp::load(p)?,
        None => defaults::load_default()?,
    };
    let scenario = match &a.scenario {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| Error::Io(format!("cannot read the scenario {}: {e}", p.display())))?;
            Scenario::parse(&text, &p.display().to_string())?
        }
        None => defaults::default_scenario(),
    };
    let mut overrides = Vec::new();
    for s in &a.set {
        overrides.push(parse_set(s).map_err(|m| Error::Config(system::ConfigError(m)))?);
    }
    let opts = BuildOptions { fmu_dir: a.fmu_dir.clone(), overrides, stop_time_s: a.stop, seed: a.seed };
    MissionPlan::new(system::build(&loaded, &scenario, &opts)?)
}
