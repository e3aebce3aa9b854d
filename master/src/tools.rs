//! The commands of `adcs` that need the unit crates themselves: `adcs bench` (the same loop
//! through the FMUs and calling the crates directly) and `adcs analyze` (the linear design of
//! the pointing loop, from the GNC crate). They are examples of this crate
//! (`master/examples/adcs-bench.rs`, `adcs-analyze.rs`), whose dev-dependencies are the unit
//! crates, so that `adcs` itself, the importer, never links the physics it treats as black
//! boxes. `adcs bench …` and `adcs analyze …` run them with the same arguments, like git's
//! and cargo's external subcommands; the options are declared here, once, for both.
//!
//! Build them with `cargo build --release -p adcs_master --examples` (a test build, `cargo
//! test`, builds them too): they are then in `target/<profile>/examples/`, beside the `adcs`
//! of the same profile in `target/<profile>/`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `adcs bench`.
#[derive(clap::Args, Clone, Debug)]
pub struct BenchArgs {
    /// Repetitions of each loop (the minimum and the median are reported)
    #[arg(long, default_value_t = 5)]
    pub repeat: usize,
    /// Stop time [s] (default: the scenario's, 3 orbits)
    #[arg(long)]
    pub stop: Option<f64>,
    /// Folder holding the FMUs
    #[arg(long, value_name = "DIR")]
    pub fmu_dir: Option<std::path::PathBuf>,
    /// Parameter overrides, for both loops (the direct loop builds the units' parameters from
    /// the same values)
    #[arg(long = "set", value_name = "COMP.VAR=VALUE")]
    pub set: Vec<String>,
}

/// Options of `adcs analyze`.
#[derive(clap::Args, Clone, Debug)]
pub struct AnalyzeArgs {
    /// Output folder
    #[arg(long, default_value = "out/analyze")]
    pub out: PathBuf,
    /// GNC sample time T (its communication step) [s]
    #[arg(long, default_value_t = 0.1)]
    pub sample_time: f64,
    /// Pure loop delay d beyond the zero-order hold [s]
    #[arg(long, default_value_t = 0.0)]
    pub delay: f64,
    /// Gains and inertia instead of the GNC defaults: gnc.kp=[..], gnc.kd=[..], gnc.J=[[..],..]
    #[arg(long = "set", value_name = "gnc.VAR=VALUE")]
    pub set: Vec<String>,
}

/// Where the program `name` is looked for: `examples/` beside the running `adcs`, then the
/// folder of `adcs` itself (an installation that puts them side by side).
pub fn tool_paths(name: &str) -> Vec<PathBuf> {
    let Some(dir) = std::env::current_exe().ok().and_then(|e| e.parent().map(PathBuf::from)) else {
        return Vec::new();
    };
    vec![dir.join("examples").join(name), dir.join(name)]
}

/// Runs the program `name` with the arguments that followed the subcommand, and returns its
/// exit code (1 with a message when it cannot be found or started).
pub fn forward(name: &str) -> ExitCode {
    let args: Vec<std::ffi::OsString> = std::env::args_os().skip(2).collect();
    let candidates = tool_paths(name);
    let Some(path) = candidates.iter().find(|p| p.is_file()) else {
        eprintln!(
            "adcs: {name} was not found (looked for {}); build it with: cargo build --release -p adcs_master --examples",
            candidates.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
        );
        return ExitCode::from(1);
    };
    match std::process::Command::new(path).args(&args).status() {
        Ok(s) => ExitCode::from(s.code().map_or(1, |c| c.clamp(0, 255) as u8)),
        Err(e) => {
            eprintln!("adcs: cannot run {}: {e}", path.display());
            ExitCode::from(1)
        }
    }
}
