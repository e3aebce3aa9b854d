//! `adcs`: runs FMI 2.0 co-simulations described in SSP and reports the ADCS mission.

use adcs_master::cli::{plan_of, SystemArgs};
use adcs_master::mission::{run, MissionPlan, RunOptions};
use adcs_master::report;
use adcs_master::tools::{self, AnalyzeArgs, BenchArgs};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "adcs",
    version,
    about = "Co-simulation master for FMI 2.0 CS units: the ADCS mission (plant → sensors → GNC)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a system (default: the 3-orbit default mission) and write results, figures, report and plots
    Run {
        #[command(flatten)]
        sys: SystemArgs,
        /// Output folder
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Do not draw the plots
        #[arg(long)]
        no_plots: bool,
        /// Do not show the units' messages as they come (they are still in log.txt)
        #[arg(long, short)]
        quiet: bool,
        /// Exit with code 3 when the run completes but a requirement fails
        #[arg(long)]
        strict: bool,
        /// Replay run I of a Monte Carlo campaign (bit for bit), with full results and plots
        #[arg(long, value_name = "I")]
        case: Option<u64>,
        /// The campaign of --case (default: the embedded master/systems/campaign.toml)
        #[arg(long, value_name = "FILE.toml", requires = "case")]
        campaign: Option<PathBuf>,
    },
    /// Monte Carlo campaign: N dispersed runs in parallel, campaign.csv, summary.json, plots, report
    Montecarlo(McCommand),
    /// Check a system and scenario without running them (connections, types, causalities, steps)
    Check {
        #[command(flatten)]
        sys: SystemArgs,
    },
    /// Linear design of the pointing loop: Bode of L, S, T and Nyquist per axis, with the margins
    Analyze(AnalyzeArgs),
    /// Wall time of the 3-orbit mission through the FMUs, and of the same loop calling the unit crates directly
    Bench(BenchArgs),
}

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
struct McCommand {
    #[command(subcommand)]
    action: Option<McAction>,
    #[command(flatten)]
    run: McRunArgs,
}

#[derive(Subcommand)]
enum McAction {
    /// Merge the output folders of the shards of one campaign into the summary one machine gives
    Merge {
        /// Output folder
        #[arg(long)]
        out: PathBuf,
        /// The shards' output folders
        #[arg(required = true, value_name = "SHARD_DIR")]
        shards: Vec<PathBuf>,
        /// Do not draw the plots
        #[arg(long)]
        no_plots: bool,
    },
}

#[derive(Args)]
struct McRunArgs {
    /// Number of runs of the campaign (default: the campaign file's `runs`)
    #[arg(long, value_name = "N")]
    runs: Option<u64>,
    /// Output folder
    #[arg(long, required = true)]
    out: Option<PathBuf>,
    /// Only the runs i ≡ k (mod K), for running the campaign on several machines
    #[arg(long, value_name = "k/K")]
    shard: Option<String>,
    /// The campaign (default: the embedded master/systems/campaign.toml)
    #[arg(long, value_name = "FILE.toml")]
    campaign: Option<PathBuf>,
    /// Worker threads (default: the number of cores)
    #[arg(long, value_name = "T")]
    threads: Option<usize>,
    /// Folder holding the FMUs (each component's FMU is DIR/<file name of its source>)
    #[arg(long, value_name = "DIR")]
    fmu_dir: Option<PathBuf>,
    /// Do not draw the plots
    #[arg(long)]
    no_plots: bool,
    /// No progress bar, no summary on the terminal
    #[arg(long, short)]
    quiet: bool,
}

/// `adcs montecarlo merge`.
fn merge(out: &std::path::Path, shards: &[PathBuf], plots: bool) -> ExitCode {
    match adcs_master::montecarlo::summarize(shards, out, plots) {
        Ok(s) => {
            print_summary(out, &s);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("adcs: {e}");
            ExitCode::from(1)
        }
    }
}

fn print_summary(out: &std::path::Path, s: &adcs_master::montecarlo::Summary) {
    print!("{}", adcs_master::montecarlo::summary_text(s));
    println!("summary: {}   report: {}", out.join("summary.json").display(), out.join("report.md").display());
}

/// `adcs montecarlo`: exit code 2 for bad options, 1 when refused or when a file cannot be written.
fn montecarlo(cmd: McCommand) -> ExitCode {
    use adcs_master::campaign::Campaign;
    use adcs_master::montecarlo::{self as mc, McOptions};
    if let Some(McAction::Merge { out, shards, no_plots }) = cmd.action {
        return merge(&out, &shards, !no_plots);
    }
    let a = cmd.run;
    let out = a.out.expect("--out is required");
    let shard = match a.shard.as_deref().map(mc::parse_shard).transpose() {
        Ok(s) => s.unwrap_or((0, 1)),
        Err(m) => {
            eprintln!("adcs: {m}");
            return ExitCode::from(2);
        }
    };
    if a.runs == Some(0) {
        eprintln!("adcs: --runs 0: a campaign has at least one run");
        return ExitCode::from(2);
    }
    let prepared = Campaign::load(a.campaign.as_deref()).and_then(|c| {
        let runs = a.runs.or(c.runs).ok_or_else(|| {
            adcs_master::Error::Run("the number of runs: give --runs N (the campaign file sets none)".into())
        })?;
        Ok((runs, mc::prepare(c, a.fmu_dir.clone(), runs)?))
    });
    let (runs, prepared) = match prepared {
        Ok(x) => x,
        Err(e) => {
            eprintln!("adcs: refused: {e}");
            return ExitCode::from(1);
        }
    };
    let threads = a.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let opts = McOptions { runs, shard, threads, progress: !a.quiet, plots: !a.no_plots };
    if !a.quiet {
        eprintln!(
            "campaign `{}`: {} of {runs} runs on {threads} thread(s), stop {} s",
            prepared.campaign.name,
            if shard.1 == 1 { "all".to_string() } else { format!("runs i ≡ {} (mod {})", shard.0, shard.1) },
            prepared.identity.stop_time_s
        );
    }
    let r = match mc::run_campaign(&prepared, &opts, &out) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("adcs: {e}");
            return ExitCode::from(1);
        }
    };
    if !a.quiet {
        let n = r.info.indices;
        let wall = r.info.wall_time_s;
        println!(
            "{n} runs in {wall:.1} s of wall time ({:.3} s per run), {} failed",
            wall / (n.max(1) as f64),
            r.info.failed
        );
        match &r.summary {
            Some(s) => print_summary(&out, s),
            None => println!(
                "shard {}/{} written to {}; merge all shards with: adcs montecarlo merge --out DIR SHARD_DIR...",
                shard.0,
                shard.1,
                out.display()
            ),
        }
    }
    ExitCode::SUCCESS
}

fn describe(mission: &MissionPlan) -> String {
    let plan = &mission.system;
    let s = &plan.schedule;
    let order: Vec<&str> = s.order.iter().map(|&k| plan.components[k].name.as_str()).collect();
    let mut o = format!(
        "system {} ({}): {} components, {} connections; tick {} s, stop {} s ({} ticks); order {}\n",
        plan.name,
        plan.ssd_label,
        plan.components.len(),
        plan.connection_count,
        s.tick_s(),
        s.time_s(s.stop_tick),
        s.stop_tick,
        order.join(" → ")
    );
    for (k, c) in plan.components.iter().enumerate() {
        o.push_str(&format!(
            "  {}: {} ({}), step {} s = {} ticks, {} parameter values\n",
            c.name,
            c.fmu.path.display(),
            c.fmu.model_identifier,
            c.step_s,
            s.periods[k],
            c.parameters.len()
        ));
    }
    if !plan.unconnected_inputs.is_empty() {
        o.push_str(&format!("  unconnected inputs (start values kept): {}\n", plan.unconnected_inputs.join(", ")));
    }
    match &mission.metrics {
        Ok(_) => o.push_str("  mission figures: on\n"),
        Err(why) => o.push_str(&format!("  mission figures: off ({why})\n")),
    }
    o
}

/// The options of `adcs run`.
struct RunArgs {
    sys: SystemArgs,
    out: PathBuf,
    no_plots: bool,
    quiet: bool,
    strict: bool,
    case: Option<u64>,
    campaign: Option<PathBuf>,
}

/// The campaign and the inputs of the run `--case` replays.
type CaseOf = Option<(adcs_master::montecarlo::Prepared, adcs_master::campaign::CaseInputs)>;

/// The plan of `adcs run`: the system's, or the campaign's run `--case i` (with its inputs).
fn run_plan(a: &RunArgs) -> Result<(MissionPlan, CaseOf), ExitCode> {
    let planned = match a.case {
        None => plan_of(&a.sys).map(|p| (p, None)),
        Some(i) => {
            let s = &a.sys;
            if s.system.is_some() || s.scenario.is_some() || !s.set.is_empty() || s.stop.is_some() || s.seed.is_some() {
                eprintln!("adcs: --case replays a campaign's run as the campaign defines it: give only --campaign (and --fmu-dir, --out)");
                return Err(ExitCode::from(2));
            }
            adcs_master::campaign::Campaign::load(a.campaign.as_deref())
                .and_then(|c| adcs_master::montecarlo::prepare(c, s.fmu_dir.clone(), i + 1))
                .and_then(|p| {
                    let (plan, inputs) = adcs_master::montecarlo::case_plan(&p, i).map_err(adcs_master::Error::Run)?;
                    Ok((plan, Some((p, inputs))))
                })
        }
    };
    planned.map_err(|e| {
        eprintln!("adcs: refused: {e}");
        ExitCode::from(1)
    })
}

/// `case.json` of a replayed campaign run, and its line on the terminal.
fn write_case(out: &std::path::Path, case: CaseOf, r: &adcs_master::mission::RunReport) -> Result<(), ExitCode> {
    let Some((p, inputs)) = case else { return Ok(()) };
    let (rec, _) = adcs_master::montecarlo::record_of(inputs.index, Some(inputs), r);
    let case = serde_json::json!({
        "campaign": p.campaign.name,
        "campaign_seed": p.campaign.seed,
        "inputs_fnv1a64": p.identity.inputs_fnv1a64,
        "record": rec,
    });
    let cj = out.join("case.json");
    if let Err(e) = std::fs::write(&cj, serde_json::to_string_pretty(&case).expect("plain values") + "\n") {
        eprintln!("adcs: cannot write {}: {e}", cj.display());
        return Err(ExitCode::from(1));
    }
    println!(
        "campaign `{}` run {}: {}{}",
        p.campaign.name,
        rec.index,
        rec.status,
        rec.reason.as_deref().and_then(|s| s.lines().next()).map_or(String::new(), |s| format!(" ({s})"))
    );
    Ok(())
}

/// `adcs run`: exit code 1 when refused or when a unit failed, 3 with --strict when a
/// requirement failed.
fn run_command(a: RunArgs) -> ExitCode {
    let (plan, case) = match run_plan(&a) {
        Ok(x) => x,
        Err(code) => return code,
    };
    if !a.quiet {
        eprint!("{}", describe(&plan));
    }
    let out = &a.out;
    let opts = RunOptions { out_dir: Some(out.clone()), progress: !a.quiet, echo_log: !a.quiet };
    let written = run(&plan, &opts).and_then(|mut r| {
        let files = report::write_all(out, &plan, &r, !a.no_plots)?;
        r.files.extend(files);
        Ok(r)
    });
    let r = match written {
        Ok(r) => r,
        Err(e) => {
            eprintln!("adcs: {e}");
            return ExitCode::from(1);
        }
    };
    if let Err(code) = write_case(out, case, &r) {
        return code;
    }
    print!("{}", report::summary_text(&r));
    println!("report: {}", out.join("report.md").display());
    println!("figures: {}   results: {}", out.join("metrics.json").display(), out.join("results.csv").display());
    println!("simulated {} s in {:.3} s of wall time", r.sim_time_s, r.wall_time_s);
    if let Some(f) = &r.failure {
        eprintln!("adcs: {}", f.message);
        eprintln!("adcs: the results up to t = {} s are kept in {}", f.time_s, out.display());
        return ExitCode::from(1);
    }
    if a.strict && !r.requirements_pass() {
        eprintln!("adcs: a requirement failed (--strict)");
        return ExitCode::from(3);
    }
    ExitCode::SUCCESS
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Montecarlo(cmd) => montecarlo(cmd),
        Command::Run { sys, out, no_plots, quiet, strict, case, campaign } => {
            run_command(RunArgs { sys, out, no_plots, quiet, strict, case, campaign })
        }
        Command::Check { sys } => match plan_of(&sys) {
            Ok(p) => {
                print!("{}", describe(&p));
                println!("ok");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("adcs: refused: {e}");
                ExitCode::from(1)
            }
        },
        // programs of their own, which link the unit crates (see adcs_master::tools)
        Command::Analyze(_) => tools::forward("adcs-analyze"),
        Command::Bench(_) => tools::forward("adcs-bench"),
    }
}
