//! The mission's defaults compiled into `adcs`: the default system (the SSD of the three
//! units), the default scenario (MISSION.md, 3 orbits), and where the default system's FMUs
//! are found.
//!
//! The embedded default system is treated as the file `ROOT/master/systems/adcs_default.ssd`,
//! its sources being `../../target/fmu/<unit>.fmu`, where ROOT is the first folder that has a
//! `target/fmu/` sub-folder among: the current folder and its ancestors, then the folders
//! above the `adcs` executable (which lives in `ROOT/target/<profile>/`). `--fmu-dir DIR`
//! overrides this: every component's FMU is then `DIR/<file name of its source>`.

use cosim::scenario::Scenario;
use cosim::ssp::{self, Embedded, LoadedSsd, SspError};
use std::path::{Path, PathBuf};

/// The default system of the repository, compiled in.
pub const DEFAULT_SSD: &str = include_str!("../systems/adcs_default.ssd");
/// Where the embedded default SSD lives, relative to the repository root.
pub const DEFAULT_SSD_REPO_PATH: &str = "master/systems/adcs_default.ssd";
/// The default scenario of MISSION.md (3 orbits), compiled in.
pub const DEFAULT_SCENARIO: &str = include_str!("../systems/default.toml");

/// The folder the embedded default SSD is taken to be in (see the module documentation), or
/// the folders looked in.
pub fn locate_default_root() -> Result<PathBuf, Vec<PathBuf>> {
    let mut looked = Vec::new();
    let mut candidates: Vec<PathBuf> = Vec::new();
    if let Ok(cwd) = std::env::current_dir() {
        candidates.extend(cwd.ancestors().map(Path::to_path_buf));
    }
    if let Ok(exe) = std::env::current_exe() {
        if let Some(dir) = exe.parent() {
            candidates.extend(dir.ancestors().map(Path::to_path_buf));
        }
    }
    for c in candidates {
        let t = c.join("target").join("fmu");
        if t.is_dir() {
            return Ok(c);
        }
        looked.push(t);
    }
    Err(looked)
}

/// The embedded default system, placed by [`locate_default_root`].
pub fn load_default() -> Result<LoadedSsd, SspError> {
    let treated_as = locate_default_root().map(|root| root.join(DEFAULT_SSD_REPO_PATH)).map_err(|looked| {
        format!(
            "the FMUs of the default system were not found: no target/fmu folder in {}; build them with \
             scripts/build-fmus, or pass --fmu-dir DIR",
            looked.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
        )
    });
    let embedded = Embedded {
        label: format!("embedded default ({DEFAULT_SSD_REPO_PATH})"),
        treated_as,
        missing_fmu_hint: "; build the FMUs with scripts/build-fmus, or pass --fmu-dir DIR".into(),
    };
    ssp::parse_embedded(DEFAULT_SSD, "<embedded default>", embedded)
}

/// The default scenario.
pub fn default_scenario() -> Scenario {
    Scenario::parse(DEFAULT_SCENARIO, "<embedded default scenario>").expect("the embedded scenario parses")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::MetricsConfig;

    #[test]
    fn the_default_scenario_is_the_mission() {
        let s = default_scenario();
        assert_eq!(s.stop_time_s, Some(17030.0));
        assert_eq!(s.step_s.get("plant"), Some(&0.1));
        assert_eq!(s.step_s.get("sensors"), Some(&0.1));
        assert_eq!(s.step_s.get("gnc"), Some(&0.1));
        assert_eq!(MetricsConfig::of(&s).unwrap().settling_time_s, 6500.0);
        assert!(s.record.iter().any(|r| r == "plant.omega_BN_B"));
    }

    #[test]
    fn the_default_system_parses() {
        let d = load_default().unwrap().ssd;
        let names: Vec<&str> = d.components.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["plant", "sensors", "gnc"]);
        // plant.A_BN (9) + b_B (3) → sensors; 9 sensor reals + valid + st_n + 24 star reals
        // (+ 2 sequence counters) → gnc; h_rw + r_N (4) → gnc; m_cmd + rw_torque_cmd (4) → plant;
        // r_N, v_N, omega_BN_B, sun_N, moon_N (15) → sensors (issue 17)
        let n = d.connections.len();
        assert_eq!(n, 12 + 1 + 3 + 1 + 24 + 4 + 4 + 2 + 15, "{n}");
        assert!(d.connections.iter().all(|c| c.start_connector == c.end_connector), "connected by equal names");
    }
}
