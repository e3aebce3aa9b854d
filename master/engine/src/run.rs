//! One run of a [`SystemPlan`]: instantiate, set the parameters, initialise, step to the stop
//! time, record the asked variables into `results.csv` (if asked), hand the units to a
//! [`Probe`] at its sampling instants, and return a [`RunRecord`].
//!
//! A run is fully determined by its plan (system, parameters, seed), owns its own FMU
//! instances and its own log sink, and may run on any thread next to others (Monte Carlo).
//! Whatever happens, every instance is freed (they are dropped with the run), and
//! `results.csv` keeps every row written before a failure (it is flushed row by row).

use crate::fmi::Instance;
use crate::fmu_log::{self, LogLine, LogSink};
use crate::scheduler::{Observer, Scheduler, SimError, Status, Unit, UnitError};
use crate::ssp::ScalarType;
use crate::system::{RecordVar, SystemPlan};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Write the plan's recorded variables to this CSV file (its folder is created); None: no file.
    pub results_csv: Option<PathBuf>,
    /// A progress bar on stderr, if stderr is a terminal.
    pub progress: bool,
    /// Print the units' messages as they come (prefixed with the instance name).
    pub echo_log: bool,
}

/// What a tool computes from a run, given the units at chosen instants: figures, checks, its
/// own records. The engine calls [`Probe::initialized`] once after the units' initialisation,
/// then [`Probe::sample`] at tick 0 and every [`Probe::every_ticks`] ticks, and at the last tick.
pub trait Probe {
    /// Called once, after every unit is initialised and before the first sample: read the
    /// parameters the probe needs. Errors here are the probe's to keep; the run goes on.
    fn initialized(&mut self, units: &mut [Instance]);
    /// The sampling interval in ticks (≥ 1).
    fn every_ticks(&self) -> u64;
    /// One sample at `time_s`; an error stops the run, reported against unit `.0`.
    fn sample(&mut self, time_s: f64, units: &mut [Instance]) -> Result<(), (usize, UnitError)>;
}

/// A probe that samples nothing.
pub struct NoProbe;

impl Probe for NoProbe {
    fn initialized(&mut self, _units: &mut [Instance]) {}
    fn every_ticks(&self) -> u64 {
        u64::MAX
    }
    fn sample(&mut self, _time_s: f64, _units: &mut [Instance]) -> Result<(), (usize, UnitError)> {
        Ok(())
    }
}

/// Why a run stopped early.
#[derive(Clone, Debug, PartialEq)]
pub struct RunFailure {
    pub unit: String,
    pub time_s: f64,
    /// The whole message: unit, time, call, status, and the unit's last log lines.
    pub message: String,
}

/// Everything a run produced, besides what its probe kept.
#[derive(Clone, Debug)]
pub struct RunRecord {
    pub completed: bool,
    pub failure: Option<RunFailure>,
    /// The time simulated, from the start time to the time the units reached [s].
    pub sim_time_s: f64,
    /// Wall time from instantiation to the end of the last step [s].
    pub wall_time_s: f64,
    pub log: Vec<LogLine>,
    /// Files written (`results.csv`, when asked).
    pub files: Vec<PathBuf>,
}

/// Writes the recorded variables, one row per record instant, flushed row by row.
struct Recorder {
    writer: csv::Writer<std::fs::File>,
    /// (unit, type, value references, column positions)
    groups: Vec<(usize, ScalarType, Vec<u32>, Vec<usize>)>,
    row: Vec<String>,
    reals: Vec<f64>,
    ints: Vec<i32>,
    bools: Vec<bool>,
}

impl Recorder {
    fn new(path: &Path, vars: &[RecordVar]) -> Result<Recorder, String> {
        let file = std::fs::File::create(path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        let mut writer = csv::WriterBuilder::new().buffer_capacity(1 << 16).from_writer(file);
        let mut header = vec!["time".to_string()];
        header.extend(vars.iter().map(|v| v.column.clone()));
        writer.write_record(&header).map_err(|e| e.to_string())?;
        writer.flush().map_err(|e| e.to_string())?;
        let mut groups: Vec<(usize, ScalarType, Vec<u32>, Vec<usize>)> = Vec::new();
        for (col, v) in vars.iter().enumerate() {
            let ty = match v.var.ty {
                ScalarType::Enumeration => ScalarType::Integer,
                t => t,
            };
            match groups.iter_mut().find(|g| g.0 == v.comp && g.1 == ty) {
                Some(g) => {
                    g.2.push(v.var.vr);
                    g.3.push(col + 1);
                }
                None => groups.push((v.comp, ty, vec![v.var.vr], vec![col + 1])),
            }
        }
        Ok(Recorder {
            writer,
            groups,
            row: vec![String::new(); vars.len() + 1],
            reals: Vec::new(),
            ints: Vec::new(),
            bools: Vec::new(),
        })
    }

    fn write<U: Unit>(&mut self, t: f64, units: &mut [U]) -> Result<(), (usize, UnitError)> {
        self.row[0] = format!("{t}");
        for (u, ty, vrs, cols) in &self.groups {
            let n = vrs.len();
            match ty {
                ScalarType::Real => {
                    self.reals.resize(n, 0.0);
                    units[*u].get_real(vrs, &mut self.reals).map_err(|e| (*u, e))?;
                    for (c, x) in cols.iter().zip(&self.reals) {
                        self.row[*c] = format!("{x}");
                    }
                }
                ScalarType::Integer => {
                    self.ints.resize(n, 0);
                    units[*u].get_integer(vrs, &mut self.ints).map_err(|e| (*u, e))?;
                    for (c, x) in cols.iter().zip(&self.ints) {
                        self.row[*c] = format!("{x}");
                    }
                }
                _ => {
                    self.bools.resize(n, false);
                    units[*u].get_boolean(vrs, &mut self.bools).map_err(|e| (*u, e))?;
                    for (c, x) in cols.iter().zip(&self.bools) {
                        self.row[*c] = if *x { "1".into() } else { "0".into() };
                    }
                }
            }
        }
        let io = |e: csv::Error| (0, UnitError { call: "results.csv", status: Status::Error, detail: e.to_string() });
        self.writer.write_record(&self.row).map_err(io)?;
        self.writer
            .flush()
            .map_err(|e| (0, UnitError { call: "results.csv", status: Status::Error, detail: e.to_string() }))
    }
}

struct RunObserver<'p> {
    stop_tick: u64,
    recorder: Option<Recorder>,
    record_every: u64,
    probe: &'p mut dyn Probe,
    probe_every: u64,
    progress: Option<ProgressBar>,
    progress_every: u64,
    names: Vec<String>,
    schedule_tick_ns: u64,
}

impl Observer<Instance> for RunObserver<'_> {
    fn observe(&mut self, tick: u64, time_s: f64, units: &mut [Instance]) -> Result<(), SimError> {
        let last = tick == self.stop_tick;
        let wrap = |(u, error): (usize, UnitError), names: &[String]| SimError {
            tick,
            time_s,
            unit: u,
            unit_name: if error.call == "results.csv" { "master".into() } else { names[u].clone() },
            error,
        };
        if let Some(r) = self.recorder.as_mut() {
            if tick % self.record_every == 0 || last {
                r.write(time_s, units).map_err(|e| wrap(e, &self.names))?;
            }
        }
        if tick % self.probe_every == 0 || last {
            self.probe.sample(time_s, units).map_err(|e| wrap(e, &self.names))?;
        }
        if let Some(pb) = &self.progress {
            if tick % self.progress_every == 0 || last {
                pb.set_position(tick);
                pb.set_message(format!("{:.0}", tick as f64 * self.schedule_tick_ns as f64 / 1e9));
            }
        }
        Ok(())
    }
}

/// The failure message: what, where, when, and the unit's log.
fn failure_of(e: &SimError, sink: &LogSink) -> RunFailure {
    let mut message = format!("the run stopped at t = {} s: unit `{}`: {}", e.time_s, e.unit_name, e.error);
    let tail = sink.tail_of(&e.unit_name, 20);
    if tail.is_empty() {
        message.push_str(&format!("\n  (unit `{}` logged nothing)", e.unit_name));
    } else {
        message.push_str(&format!("\n  log of `{}` (last {} messages):", e.unit_name, tail.len()));
        for l in tail {
            message.push_str(&format!("\n    {l}"));
        }
    }
    RunFailure { unit: e.unit_name.clone(), time_s: e.time_s, message }
}

/// Instantiates every component and sets its parameters.
fn instantiate(plan: &SystemPlan) -> Result<Vec<Instance>, (String, UnitError)> {
    let mut units = Vec::with_capacity(plan.components.len());
    for c in &plan.components {
        // loggingOn = false: warnings and errors only; then exactly the asked debug categories
        let mut inst = Instance::new(&c.fmu, &c.name, false).map_err(|e| {
            (c.name.clone(), UnitError { call: "fmi2Instantiate", status: Status::Error, detail: e.message })
        })?;
        if !c.debug_categories.is_empty() {
            inst.set_debug_logging(true, &c.debug_categories).map_err(|e| (c.name.clone(), e))?;
        }
        for p in &c.parameters {
            inst.set_value(&p.var, &p.value).map_err(|mut e| {
                e.detail = format!(
                    "setting `{}` = {}{}{}",
                    p.var.name,
                    p.value,
                    if e.detail.is_empty() { "" } else { ": " },
                    e.detail
                );
                (c.name.clone(), e)
            })?;
        }
        units.push(inst);
    }
    Ok(units)
}

/// Runs the plan once, with `probe` sampling the units. Errors of the output file are
/// returned; a unit's failure is not an error here but a record with `completed = false`
/// (the caller decides what it means).
pub fn run(plan: &SystemPlan, opts: &RunOptions, probe: &mut dyn Probe) -> Result<RunRecord, crate::Error> {
    let sink = LogSink::new();
    let _guard = fmu_log::capture(&sink);
    let progress = (opts.progress && std::io::stderr().is_terminal()).then(|| progress_bar(plan.schedule.stop_tick));
    if opts.echo_log {
        let pb = progress.clone();
        sink.set_echo(move |l| match &pb {
            Some(pb) => pb.println(l.to_string()),
            None => eprintln!("{l}"),
        });
    }
    let recorder = match &opts.results_csv {
        Some(p) => {
            if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir)
                    .map_err(|e| crate::Error::Io(format!("cannot create the output folder {}: {e}", dir.display())))?;
            }
            Some(Recorder::new(p, &plan.record).map_err(crate::Error::Io)?)
        }
        None => None,
    };
    let names: Vec<String> = plan.components.iter().map(|c| c.name.clone()).collect();

    let wall = Instant::now();
    let mut failure = None;
    let mut scheduler = Scheduler::new(plan.schedule.clone()).map_err(crate::Error::Run)?;
    let mut units = match instantiate(plan) {
        Ok(u) => Some(u),
        Err((unit, e)) => {
            let se = SimError { tick: 0, time_s: plan.schedule.start_s, unit: 0, unit_name: unit, error: e };
            failure = Some(failure_of(&se, &sink));
            None
        }
    };
    if let Some(units) = units.as_mut() {
        let r = (|| {
            scheduler.initialize(units)?;
            probe.initialized(units);
            let mut obs = RunObserver {
                stop_tick: plan.schedule.stop_tick,
                recorder,
                record_every: plan.record_every_ticks,
                probe_every: probe.every_ticks().max(1),
                probe: &mut *probe,
                progress: progress.clone(),
                progress_every: (plan.schedule.stop_tick / 500).max(1),
                names: names.clone(),
                schedule_tick_ns: plan.schedule.tick_ns,
            };
            obs.observe(0, scheduler.time_s(), units).and_then(|_| scheduler.run(units, &mut obs))?;
            scheduler.terminate(units)
        })();
        if let Err(e) = r {
            failure = Some(failure_of(&e, &sink));
        }
    }
    let wall_time_s = wall.elapsed().as_secs_f64();
    drop(units); // fmi2FreeInstance of every instance
    if let Some(pb) = &progress {
        pb.finish_and_clear();
    }
    sink.clear_echo();
    Ok(RunRecord {
        completed: failure.is_none(),
        failure,
        sim_time_s: scheduler.time_s() - scheduler.schedule().start_s,
        wall_time_s,
        log: sink.lines(),
        files: opts.results_csv.iter().cloned().collect(),
    })
}

fn progress_bar(stop_tick: u64) -> ProgressBar {
    let pb = ProgressBar::new(stop_tick);
    pb.set_style(
        ProgressStyle::with_template("[{bar:30}] {percent:>3}% t = {msg} s, {eta} left")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    pb.set_message("0");
    pb
}
