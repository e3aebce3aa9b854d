//! The ADCS mission on top of the engine: which component is the truth and which the GNC,
//! which of their variables carry the attitude, the rate and the mode (the scenario's
//! `[metrics]` table, with names), the [`Probe`] that samples them during a run, and
//! [`run`]: one engine run, its figures, and the files of the report.

use crate::figures::{self, Check};
use crate::metrics::{self, Figures, Mat3, MetricSettings, Sample, Trajectory, IDENTITY};
use cosim::fmi::{Fmu, Instance};
use cosim::fmu_log::LogLine;
use cosim::run::{Probe, RunFailure, RunOptions as EngineOptions};
use cosim::scenario::{Scenario, ScenarioError};
use cosim::scheduler::{Unit, UnitError};
use cosim::ssp::ScalarType;
use cosim::system::{self, mat3_names, vec3_names, ConfigError, SystemPlan};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::sync::Arc;

/// The names of the variables the figures read; the defaults are the interface contract's.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct MetricVariables {
    /// Truth: the attitude DCM (3×3), the body rate (3), the wheel momentum, the applied dipole
    /// (3) and the applied wheel torque.
    pub attitude: String,
    pub rate: String,
    pub wheel_momentum: String,
    pub dipole_applied: String,
    pub wheel_torque_applied: String,
    /// GNC: the estimated attitude DCM (3×3), the estimated rate (3), the mode (Integer) and,
    /// when the GNC has one, the target DCM (3×3; the identity otherwise).
    pub attitude_estimate: String,
    pub rate_estimate: String,
    pub mode: String,
    pub target: String,
    /// Star tracker (the `tracker` component, optional): its status (Integer, ICD codes 0..6).
    pub tracker_status: String,
    /// Parameters read after initialisation for the limits (the MISSION.md values where a
    /// unit has none): truth `orbit_a`, `mtq_max`, `rw_h_max`, `rw_inertia`, `rw_speed_max`;
    /// GNC `handover_rate`.
    pub orbit_a: String,
    pub mtq_max: String,
    pub rw_h_max: String,
    pub rw_inertia: String,
    pub rw_speed_max: String,
    pub handover_rate: String,
}

impl Default for MetricVariables {
    fn default() -> Self {
        MetricVariables {
            attitude: "A_BN".into(),
            rate: "omega_BN_B".into(),
            wheel_momentum: "h_rw".into(),
            dipole_applied: "m_applied".into(),
            wheel_torque_applied: "rw_torque_applied".into(),
            attitude_estimate: "A_BN_est".into(),
            rate_estimate: "omega_BN_B_est".into(),
            mode: "mode".into(),
            target: "A_BN_target".into(),
            tracker_status: "st_status".into(),
            orbit_a: "orbit_a".into(),
            mtq_max: "mtq_max".into(),
            rw_h_max: "rw_h_max".into(),
            rw_inertia: "rw_inertia".into(),
            rw_speed_max: "rw_speed_max".into(),
            handover_rate: "handover_rate".into(),
        }
    }
}

/// The scenario's `[metrics]` table: which components play the plant and the GNC for the
/// mission figures, the variables they read, and how the figures are evaluated.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct MetricsConfig {
    /// Compute the mission figures.
    pub enabled: bool,
    /// The component that gives the truth.
    pub truth: String,
    /// The component that gives the estimate and the mode.
    pub gnc: String,
    /// The star tracker's component, for its availability (optional: a system without it, or
    /// without its status output, has no availability figures).
    pub tracker: String,
    /// Time after the handover before the pointing figures are evaluated [s].
    pub settling_time_s: f64,
    /// Sampling interval of the figures; default: every common communication point of the
    /// two components (0.1 s in the default loop) [s].
    pub sample_interval_s: Option<f64>,
    /// Detumbling threshold on the true ‖ω‖ [rad/s].
    pub detumble_rate_rad_s: f64,
    /// The `mode` value of POINTING.
    pub pointing_mode: i32,
    /// Orbital period [s]; default: from the truth component's `orbit_a`.
    pub orbit_period_s: Option<f64>,
    /// The variables read (`[metrics.variables]`).
    pub variables: MetricVariables,
}

impl Default for MetricsConfig {
    fn default() -> Self {
        MetricsConfig {
            enabled: true,
            truth: "plant".into(),
            gnc: "gnc".into(),
            tracker: "sensors".into(),
            settling_time_s: 6500.0,
            sample_interval_s: None,
            detumble_rate_rad_s: 0.05,
            pointing_mode: 2,
            orbit_period_s: None,
            variables: MetricVariables::default(),
        }
    }
}

impl MetricsConfig {
    /// The `[metrics]` table of a scenario, checked (unknown keys and wrong types refused).
    pub fn of(scenario: &Scenario) -> Result<MetricsConfig, ScenarioError> {
        toml::Value::Table(scenario.metrics.clone())
            .try_into()
            .map_err(|e| ScenarioError(format!("invalid scenario: [metrics]: {e}")))
    }
}

/// The value references the figures read, and where the limits come from.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricsPlan {
    pub truth: usize,
    pub gnc: usize,
    /// Truth: attitude (9), rate (3), wheel momentum, applied dipole (3), wheel torque (17).
    pub truth_reals: Vec<u32>,
    /// GNC: estimated attitude (9), estimated rate (3) (12).
    pub gnc_reals: Vec<u32>,
    pub gnc_mode: u32,
    pub every_ticks: u64,
    /// Optional parameter value references read after initialisation for the limits.
    pub truth_orbit_a: Option<u32>,
    pub truth_mtq_max: Option<u32>,
    pub truth_rw_h_max: Option<u32>,
    pub truth_rw_inertia: Option<u32>,
    pub truth_rw_speed_max: Option<u32>,
    /// The GNC's target DCM, when it has one (else the target is the identity).
    pub gnc_target: Option<Vec<u32>>,
    pub gnc_handover_rate: Option<u32>,
    /// The tracker's component and the value reference of its status, when it has one.
    pub tracker_status: Option<(usize, u32)>,
}

/// A system plan with the mission's view of it: what [`run`] executes.
#[derive(Clone, Debug)]
pub struct MissionPlan {
    pub system: SystemPlan,
    pub config: MetricsConfig,
    /// The mission figures' plan, or why there are none.
    pub metrics: Result<MetricsPlan, String>,
}

impl MissionPlan {
    /// The mission's view of a checked system plan (its scenario's `[metrics]`).
    pub fn new(system: SystemPlan) -> Result<MissionPlan, crate::Error> {
        let config = MetricsConfig::of(&system.scenario)?;
        let metrics = metrics_plan(&system, &config)?;
        Ok(MissionPlan { system, config, metrics })
    }
}

fn metrics_plan(plan: &SystemPlan, m: &MetricsConfig) -> Result<Result<MetricsPlan, String>, ConfigError> {
    if !m.enabled {
        return Ok(Err("switched off in the scenario ([metrics] enabled = false)".into()));
    }
    let comp = |name: &str| plan.components.iter().position(|c| c.name == name);
    let (Some(truth), Some(gnc)) = (comp(&m.truth), comp(&m.gnc)) else {
        let names = plan.components.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ");
        return Ok(Err(format!(
            "the system has no component `{}` (truth) and `{}` (GNC) named in [metrics]; components: {names}",
            m.truth, m.gnc
        )));
    };
    let fmu = |k: usize| -> &Arc<Fmu> { &plan.components[k].fmu };
    let need = |k: usize, names: Vec<String>, ty: ScalarType| -> Result<Vec<u32>, String> {
        let cname = &plan.components[k].name;
        names
            .iter()
            .map(|n| match fmu(k).variable(n) {
                Some(v) if v.ty == ty => Ok(v.vr),
                Some(v) => Err(format!("`{cname}.{n}` is {} where the figures need {ty}", v.ty)),
                None => Err(format!("component `{cname}` has no variable `{n}`")),
            })
            .collect()
    };
    let v = &m.variables;
    let mut truth_names = mat3_names(&v.attitude);
    truth_names.extend(vec3_names(&v.rate));
    truth_names.push(v.wheel_momentum.clone());
    truth_names.extend(vec3_names(&v.dipole_applied));
    truth_names.push(v.wheel_torque_applied.clone());
    let mut gnc_names = mat3_names(&v.attitude_estimate);
    gnc_names.extend(vec3_names(&v.rate_estimate));
    let r = (|| {
        let truth_reals = need(truth, truth_names, ScalarType::Real)?;
        let gnc_reals = need(gnc, gnc_names, ScalarType::Real)?;
        let gnc_mode = need(gnc, vec![v.mode.clone()], ScalarType::Integer)?[0];
        Ok::<_, String>((truth_reals, gnc_reals, gnc_mode))
    })();
    let (truth_reals, gnc_reals, gnc_mode) = match r {
        Ok(x) => x,
        Err(m) => return Ok(Err(m)),
    };
    let s = &plan.schedule;
    let common = system::lcm(s.periods[truth], s.periods[gnc]);
    let every_ticks = match m.sample_interval_s {
        None => common,
        Some(x) => {
            let k = system::whole_multiple(x * 1e9, s.tick_ns).ok_or_else(|| {
                ConfigError(format!("[metrics] sample_interval_s = {x} s is not a whole number of ticks"))
            })?;
            if k % common != 0 {
                return Err(ConfigError(format!(
                    "[metrics] sample_interval_s = {x} s is not a multiple of {} s, where `{}` and `{}` are both at a communication point",
                    common as f64 * s.tick_ns as f64 / 1e9,
                    m.truth,
                    m.gnc
                )));
            }
            k
        }
    };
    let opt = |k: usize, n: &str| fmu(k).variable(n).filter(|v| v.ty == ScalarType::Real).map(|v| v.vr);
    let gnc_target = mat3_names(&v.target).iter().map(|n| opt(gnc, n)).collect::<Option<Vec<u32>>>();
    let tracker_status = comp(&m.tracker)
        .and_then(|k| fmu(k).variable(&v.tracker_status).filter(|x| x.ty == ScalarType::Integer).map(|x| (k, x.vr)));
    Ok(Ok(MetricsPlan {
        truth,
        gnc,
        truth_reals,
        gnc_reals,
        gnc_mode,
        every_ticks,
        truth_orbit_a: opt(truth, &v.orbit_a),
        truth_mtq_max: opt(truth, &v.mtq_max),
        truth_rw_h_max: opt(truth, &v.rw_h_max),
        truth_rw_inertia: opt(truth, &v.rw_inertia),
        truth_rw_speed_max: opt(truth, &v.rw_speed_max),
        gnc_target,
        gnc_handover_rate: opt(gnc, &v.handover_rate),
        tracker_status,
    }))
}

/// Samples the truth and the estimate for the figures (the engine's [`Probe`]).
struct Sampler<'p> {
    plan: &'p MetricsPlan,
    config: &'p MetricsConfig,
    settings: Option<MetricSettings>,
    target: Mat3,
    truth: Vec<f64>,
    gnc: Vec<f64>,
    trajectory: Trajectory,
}

fn read_opt(inst: &mut Instance, vr: Option<u32>) -> Option<f64> {
    vr.and_then(|v| inst.get_real_one(v).ok())
}

impl Probe for Sampler<'_> {
    /// Figure settings from the units' own parameters, falling back to the mission values of
    /// MISSION.md where a unit has no such parameter.
    fn initialized(&mut self, units: &mut [Instance]) {
        let (mp, m) = (self.plan, self.config);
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
        if let Some(vrs) = &mp.gnc_target {
            let mut x = [0.0; 9];
            if g.get_real(vrs, &mut x).is_ok() {
                self.target = x;
            }
        }
        let orbit_period_s = m.orbit_period_s.or(orbit_a.map(metrics::orbit_period_s)).unwrap_or(5676.98);
        self.settings = Some(MetricSettings {
            settling_time_s: m.settling_time_s,
            detumble_rate_rad_s: m.detumble_rate_rad_s,
            handover_rate_rad_s: handover,
            pointing_mode: m.pointing_mode,
            orbit_period_s,
            mtq_max_am2: mtq_max,
            rw_h_limit_nms: rw_h_max.min(rw_speed),
        });
    }

    fn every_ticks(&self) -> u64 {
        self.plan.every_ticks
    }

    fn sample(&mut self, t: f64, units: &mut [Instance]) -> Result<(), (usize, UnitError)> {
        let p = self.plan;
        units[p.truth].get_real(&p.truth_reals, &mut self.truth).map_err(|e| (p.truth, e))?;
        units[p.gnc].get_real(&p.gnc_reals, &mut self.gnc).map_err(|e| (p.gnc, e))?;
        let mut mode = [0];
        units[p.gnc].get_integer(&[p.gnc_mode], &mut mode).map_err(|e| (p.gnc, e))?;
        let tracker_status = match p.tracker_status {
            Some((k, vr)) => {
                let mut st = [0];
                units[k].get_integer(&[vr], &mut st).map_err(|e| (k, e))?;
                Some(st[0])
            }
            None => None,
        };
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
            tracker_status,
        };
        self.trajectory.push(&s, &self.target);
        Ok(())
    }
}

/// How to run a mission.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Write results.csv here (None: no file); the report's files are written by
    /// [`crate::report::write_all`].
    pub out_dir: Option<PathBuf>,
    /// A progress bar on stderr, if stderr is a terminal.
    pub progress: bool,
    /// Print the units' messages as they come (prefixed with the instance name).
    pub echo_log: bool,
}

/// Everything a mission run produced.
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

/// Runs the mission once: the engine's run with the figures' probe (and, with `out_dir`, its
/// `results.csv`), then the figures, the requirements and goals. Errors of the output file
/// are returned; a unit's failure is a report with `completed = false`, whose figures
/// are computed from the samples it reached.
pub fn run(plan: &MissionPlan, opts: &RunOptions) -> Result<RunReport, crate::Error> {
    if let Some(dir) = &opts.out_dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| crate::Error::Io(format!("cannot create the output folder {}: {e}", dir.display())))?;
    }
    let engine_opts = EngineOptions {
        results_csv: opts.out_dir.as_ref().map(|d| d.join("results.csv")),
        progress: opts.progress,
        echo_log: opts.echo_log,
    };
    let mut sampler = plan.metrics.as_ref().ok().map(|mp| Sampler {
        plan: mp,
        config: &plan.config,
        settings: None,
        target: IDENTITY,
        truth: vec![0.0; mp.truth_reals.len()],
        gnc: vec![0.0; mp.gnc_reals.len()],
        trajectory: Trajectory::default(),
    });
    let record = match sampler.as_mut() {
        Some(s) => cosim::run::run(&plan.system, &engine_opts, s)?,
        None => cosim::run::run(&plan.system, &engine_opts, &mut cosim::run::NoProbe)?,
    };
    let (trajectory, settings) = sampler.map(|s| (s.trajectory, s.settings)).unwrap_or_default();
    let (figures, requirements, goals, metrics_note) = match (&plan.metrics, &settings) {
        (Ok(_), Some(s)) => {
            let f = metrics::compute(&trajectory, s);
            let r = figures::requirements(&f, s);
            let g = figures::goals(&f, s);
            (Some(f), r, g, None)
        }
        (Err(why), _) => (None, Vec::new(), Vec::new(), Some(why.clone())),
        (Ok(_), None) => {
            (None, Vec::new(), Vec::new(), Some("the run failed before the figures could be set up".into()))
        }
    };
    let report = RunReport {
        completed: record.completed,
        failure: record.failure,
        sim_time_s: record.sim_time_s,
        wall_time_s: record.wall_time_s,
        trajectory,
        figures,
        settings,
        requirements,
        goals,
        metrics_note,
        log: record.log,
        files: record.files,
    };
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_table_is_checked() {
        let s = Scenario::parse("[metrics]\nsettle = 3", "t").unwrap();
        let e = MetricsConfig::of(&s).unwrap_err();
        assert!(e.0.contains("[metrics]") && e.0.contains("settle"), "{e}");
        let s = Scenario::parse("[metrics]\ntruth = \"body\"\n[metrics.variables]\nattitude = \"R\"", "t").unwrap();
        let c = MetricsConfig::of(&s).unwrap();
        assert_eq!((c.truth.as_str(), c.variables.attitude.as_str()), ("body", "R"));
        assert_eq!(c.variables.rate, "omega_BN_B");
        assert_eq!(MetricsConfig::of(&Scenario::parse("", "t").unwrap()).unwrap(), MetricsConfig::default());
    }

    /// A plan is shared by the runs of a campaign, on any thread.
    #[test]
    fn a_plan_is_send_and_sync() {
        fn shared<T: Send + Sync>() {}
        shared::<MissionPlan>();
        shared::<RunReport>();
    }
}
