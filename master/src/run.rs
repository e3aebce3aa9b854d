//! One run of a [`SystemPlan`]: instantiate, set the parameters, initialise, step to the stop
//! time, record, compute the figures, write the outputs.
//!
//! A run is fully determined by its plan (system, parameters, seed), owns its own FMU
//! instances and its own log sink, and may run on any thread next to others (Monte Carlo).
//! Whatever happens, every instance is freed (they are dropped with the run), `results.csv`
//! keeps every row written before a failure (it is flushed row by row), and the figures of a
//! failed run are computed from the samples it reached and marked incomplete.

use crate::fmi::Instance;
use crate::fmu_log::{self, LogLine, LogSink};
use crate::metrics::{self, Check, Figures, Mat3, MetricSettings, Sample, Trajectory, IDENTITY};
use crate::scheduler::{Observer, Scheduler, SimError, Status, Unit, UnitError};
use crate::ssp::ScalarType;
use crate::system::{MetricsPlan, RecordVar, SystemPlan};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Write results.csv, metrics.json, report.md, log.txt and plots here (None: no files).
    pub out_dir: Option<PathBuf>,
    /// A progress bar on stderr, if stderr is a terminal.
    pub progress: bool,
    /// Print the units' messages as they come (prefixed with the instance name).
    pub echo_log: bool,
    /// Draw the plots (needs `out_dir`).
    pub plots: bool,
}

/// Why a run stopped early.
#[derive(Clone, Debug, PartialEq)]
pub struct RunFailure {
    pub unit: String,
    pub time_s: f64,
    /// The whole message: unit, time, call, status, and the unit's last log lines.
    pub message: String,
}

/// Everything a run produced.
#[derive(Clone, Debug)]
pub struct RunReport {
    pub completed: bool,
    pub failure: Option<RunFailure>,
    /// The time simulated, from the start time to the time the units reached [s] (the figures'
    /// times count from the start as well).
    pub sim_time_s: f64,
    /// Wall time from instantiation to the end of the last step [s].
    pub wall_time_s: f64,
    pub trajectory: Trajectory,
    /// The figures, when the system has what they need.
    pub figures: Option<Figures>,
    pub settings: Option<MetricSettings>,
    pub requirements: Vec<Check>,
    pub goals: Vec<Check>,
    /// Why there are no figures.
    pub metrics_note: Option<String>,
    pub log: Vec<LogLine>,
    /// Files written.
    pub files: Vec<PathBuf>,
}

impl RunReport {
    /// Completed, and every requirement met.
    pub fn requirements_pass(&self) -> bool {
        self.completed && !self.requirements.is_empty() && self.requirements.iter().all(|c| c.pass)
    }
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

/// Samples the truth and the estimate for the figures.
struct Sampler<'p> {
    plan: &'p MetricsPlan,
    target: Mat3,
    truth: Vec<f64>,
    gnc: Vec<f64>,
    trajectory: Trajectory,
}

impl Sampler<'_> {
    fn sample<U: Unit>(&mut self, t: f64, units: &mut [U]) -> Result<(), (usize, UnitError)> {
        let p = self.plan;
        units[p.truth].get_real(&p.truth_reals, &mut self.truth).map_err(|e| (p.truth, e))?;
        units[p.gnc].get_real(&p.gnc_reals, &mut self.gnc).map_err(|e| (p.gnc, e))?;
        let mut mode = [0];
        units[p.gnc].get_integer(&[p.gnc_mode], &mut mode).map_err(|e| (p.gnc, e))?;
        let x = &self.truth;
        let g = &self.gnc;
        let s = Sample {
            t_s: t,
            a_bn: x[0..9].try_into().expect("9"),
            omega_bn_b_rad_s: [x[9], x[10], x[11]],
            h_rw_nms: x[12],
            m_applied_am2: [x[13], x[14], x[15]],
            rw_torque_applied_nm: x[16],
            a_bn_est: g[0..9].try_into().expect("9"),
            omega_bn_b_est_rad_s: [g[9], g[10], g[11]],
            mode: mode[0],
        };
        self.trajectory.push(&s, &self.target);
        Ok(())
    }
}

struct RunObserver<'p> {
    stop_tick: u64,
    recorder: Option<Recorder>,
    record_every: u64,
    sampler: Option<Sampler<'p>>,
    progress: Option<ProgressBar>,
    progress_every: u64,
    names: Vec<String>,
    schedule_tick_ns: u64,
}

impl<U: Unit> Observer<U> for RunObserver<'_> {
    fn observe(&mut self, tick: u64, time_s: f64, units: &mut [U]) -> Result<(), SimError> {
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
        if let Some(s) = self.sampler.as_mut() {
            if tick % s.plan.every_ticks == 0 || last {
                s.sample(time_s, units).map_err(|e| wrap(e, &self.names))?;
            }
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

fn read_opt(inst: &mut Instance, vr: Option<u32>) -> Option<f64> {
    vr.and_then(|v| inst.get_real_one(v).ok())
}

/// Figure settings from the units' own parameters (read after initialisation), falling back
/// to the mission values of MISSION.md where a unit has no such parameter.
fn settings_of(plan: &SystemPlan, mp: &MetricsPlan, units: &mut [Instance]) -> (MetricSettings, Mat3) {
    let m = &plan.scenario.metrics;
    let t = &mut units[mp.truth];
    let orbit_a = read_opt(t, mp.truth_orbit_a);
    let mtq_max = read_opt(t, mp.truth_mtq_max).unwrap_or(30.0);
    let rw_h_max = read_opt(t, mp.truth_rw_h_max).unwrap_or(18.0);
    let rw_speed = match (read_opt(t, mp.truth_rw_inertia), read_opt(t, mp.truth_rw_speed_max)) {
        (Some(j), Some(w)) => j * w,
        _ => f64::INFINITY,
    };
    let g = &mut units[mp.gnc];
    let handover = read_opt(g, mp.gnc_handover_rate).unwrap_or(5e-3);
    let mut target = IDENTITY;
    if let Some(vrs) = &mp.gnc_target {
        let mut x = [0.0; 9];
        if g.get_real(vrs, &mut x).is_ok() {
            target = x;
        }
    }
    let orbit_period_s = m.orbit_period_s.or(orbit_a.map(metrics::orbit_period_s)).unwrap_or(5676.98);
    (
        MetricSettings {
            settling_time_s: m.settling_time_s,
            detumble_rate_rad_s: m.detumble_rate_rad_s,
            handover_rate_rad_s: handover,
            pointing_mode: m.pointing_mode,
            orbit_period_s,
            mtq_max_am2: mtq_max,
            rw_h_limit_nms: rw_h_max.min(rw_speed),
        },
        target,
    )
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

/// Runs the plan once. Errors of the output files are returned; a unit's failure is not an
/// error here but a report with `completed = false` (the caller decides the exit code).
pub fn run(plan: &SystemPlan, opts: &RunOptions) -> Result<RunReport, crate::Error> {
    let sink = LogSink::new();
    let _guard = fmu_log::capture(&sink);
    let progress = (opts.progress && std::io::stderr().is_terminal()).then(|| {
        let pb = ProgressBar::new(plan.schedule.stop_tick);
        pb.set_style(
            ProgressStyle::with_template("[{bar:30}] {percent:>3}% t = {msg} s, {eta} left")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        pb.set_message("0");
        pb
    });
    if opts.echo_log {
        let pb = progress.clone();
        sink.set_echo(move |l| match &pb {
            Some(pb) => pb.println(l.to_string()),
            None => eprintln!("{l}"),
        });
    }
    if let Some(dir) = &opts.out_dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| crate::Error::Io(format!("cannot create the output folder {}: {e}", dir.display())))?;
    }
    let csv_path = opts.out_dir.as_ref().map(|d| d.join("results.csv"));
    let recorder = match &csv_path {
        Some(p) => Some(Recorder::new(p, &plan.record).map_err(crate::Error::Io)?),
        None => None,
    };
    let names: Vec<String> = plan.components.iter().map(|c| c.name.clone()).collect();

    let wall = Instant::now();
    let mut failure = None;
    let mut scheduler = Scheduler::new(plan.schedule.clone()).map_err(crate::Error::Run)?;
    let mut trajectory = Trajectory::default();
    let mut settings = None;
    let mut target = IDENTITY;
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
            if let Ok(mp) = &plan.metrics {
                let (s, t) = settings_of(plan, mp, units);
                settings = Some(s);
                target = t;
            }
            let mut obs = RunObserver {
                stop_tick: plan.schedule.stop_tick,
                recorder,
                record_every: plan.record_every_ticks,
                sampler: plan.metrics.as_ref().ok().map(|mp| Sampler {
                    plan: mp,
                    target,
                    truth: vec![0.0; mp.truth_reals.len()],
                    gnc: vec![0.0; mp.gnc_reals.len()],
                    trajectory: Trajectory::default(),
                }),
                progress: progress.clone(),
                progress_every: (plan.schedule.stop_tick / 500).max(1),
                names: names.clone(),
                schedule_tick_ns: plan.schedule.tick_ns,
            };
            let r = obs.observe(0, scheduler.time_s(), units).and_then(|_| scheduler.run(units, &mut obs));
            if let Some(s) = obs.sampler.take() {
                trajectory = s.trajectory;
            }
            r?;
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

    let completed = failure.is_none();
    let (figures, requirements, goals, metrics_note) = match (&plan.metrics, &settings) {
        (Ok(_), Some(s)) => {
            let f = metrics::compute(&trajectory, s);
            let r = metrics::requirements(&f, s);
            let g = metrics::goals(&f, s);
            (Some(f), r, g, None)
        }
        (Err(why), _) => (None, Vec::new(), Vec::new(), Some(why.clone())),
        (Ok(_), None) => {
            (None, Vec::new(), Vec::new(), Some("the run failed before the figures could be set up".into()))
        }
    };
    let mut report = RunReport {
        completed,
        failure,
        sim_time_s: scheduler.time_s() - scheduler.schedule().start_s,
        wall_time_s,
        trajectory,
        figures,
        settings,
        requirements,
        goals,
        metrics_note,
        log: sink.lines(),
        files: Vec::new(),
    };
    if let Some(dir) = &opts.out_dir {
        if let Some(p) = csv_path {
            report.files.push(p);
        }
        report.files.extend(crate::report::write_all(dir, plan, &report, opts.plots)?);
    }
    Ok(report)
}
