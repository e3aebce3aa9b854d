//! `adcs-bench`, run by `adcs bench` (see `adcs_master::tools`): wall time of the default mission through the three FMUs, and of the same
//! loop calling the unit crates (`adcs_plant`, `adcs_sensors`, `adcs_gnc`) directly, without
//! FMI; their ratio is the FMI overhead.
//!
//! Both loops do the same work per 0.1 s step: plant step, plant outputs → sensors, sensors
//! step, sensors and plant outputs → GNC (new samples told by the sequence counters, as the
//! GNC's FMU glue does), GNC step, command → plant. Neither records nor samples figures.
//! The direct loop builds each unit's parameters from the values the plan sets on that unit's
//! component (the system's, the scenario's, `--set`, the seed) through the unit's own variable
//! table (`adcs_fmi2::params_from_named` over the model crates `adcs_<unit>_model`, with the
//! FMU's checks and conversions), and takes the catalogue shipped in the sensors FMU, so both
//! loops compute the same trajectory: the bench checks the final states agree.

use adcs_fmi2::{params_from_named, Model, NamedValue, VarTable};
use adcs_gnc::{Gnc, GncParams, Measurements};
use adcs_gnc_model::GncFmu;
use adcs_master::cli::{plan_of, SystemArgs};
use adcs_master::mission::MetricsPlan;
use adcs_master::tools::BenchArgs;
use adcs_master::Error;
use adcs_plant::{Plant, PlantCommand, PlantOutputs, PlantParams};
use adcs_plant_model::PlantFmu;
use adcs_sensors::{Catalogue, Sensors, StarGeometry, CATALOGUE_RESOURCE_NAME};
use adcs_sensors_model::{SensorParams, SensorsFmu};
use clap::Parser;
use cosim::fmi::Instance;
use cosim::fmu_log::{self, LogSink};
use cosim::scheduler::{NoObserver, Scheduler, Unit, UnitError};
use cosim::ssp::{ParamValue, ScalarType};
use cosim::system::{ComponentPlan, ConfigError, ParamSetting, SystemPlan};
use std::sync::Arc;
use std::time::Instant;

/// Final state of a loop, to compare the two.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FinalState {
    pub omega_bn_b_rad_s: [f64; 3],
    pub h_rw_nms: f64,
    pub mode: i32,
}

/// One pass through the FMUs: instantiate, initialise, step to the end (no recording).
/// Returns (seconds for instantiation, seconds for initialisation and stepping, final state).
fn fmi_loop(plan: &SystemPlan, mp: Option<&MetricsPlan>) -> Result<(f64, f64, FinalState), Error> {
    let sink = LogSink::new();
    let _g = fmu_log::capture(&sink);
    let t0 = Instant::now();
    let mut units = Vec::new();
    for c in &plan.components {
        let mut inst = Instance::new(&c.fmu, &c.name, false)?;
        for p in &c.parameters {
            inst.set_value(&p.var, &p.value).map_err(|e| Error::Run(format!("{}: {e}", c.name)))?;
        }
        units.push(inst);
    }
    let t_inst = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut s = Scheduler::new(plan.schedule.clone()).map_err(Error::Run)?;
    s.run(&mut units, &mut NoObserver).map_err(|e| Error::Run(e.to_string()))?;
    let t_run = t1.elapsed().as_secs_f64();
    let fin = match mp {
        Some(mp) => {
            let mut x = vec![0.0; mp.truth_reals.len()];
            units[mp.truth].get_real(&mp.truth_reals, &mut x).map_err(|e| Error::Run(e.to_string()))?;
            let mut mode = [0];
            units[mp.gnc].get_integer(&[mp.gnc_mode], &mut mode).map_err(|e| Error::Run(e.to_string()))?;
            FinalState { omega_bn_b_rad_s: [x[9], x[10], x[11]], h_rw_nms: x[12], mode: mode[0] }
        }
        None => FinalState { omega_bn_b_rad_s: [f64::NAN; 3], h_rw_nms: f64::NAN, mode: 0 },
    };
    s.terminate(&mut units).map_err(|e| Error::Run(e.to_string()))?;
    Ok((t_inst, t_run, fin))
}

fn measurements(s: &Sensors, o: &PlantOutputs, mag_new: bool, st_new: bool) -> Measurements {
    let m = s.mag();
    let st = s.stars();
    Measurements {
        mag_b_t: m.b_b_t,
        mag_valid: m.valid,
        mag_new,
        st_n: st.n.min(4),
        st_s_b: st.s_b,
        st_v_n: st.v_n,
        st_new,
        h_rw_nms: o.h_rw_nms,
        r_n_m: o.r_n_m,
    }
}

/// The component of the plan that unit `M` is: the one whose FMU has `M`'s model identifier.
fn component<M: Model>(plan: &SystemPlan) -> Result<&ComponentPlan, Error> {
    let id = M::info().model_identifier;
    plan.components
        .iter()
        .find(|c| c.fmu.model_identifier == id)
        .ok_or_else(|| Error::Run(format!("the system has no {id} component")))
}

/// A setting of the plan as the value of the setter the FMU loop calls for it
/// (`cosim::fmi::Instance::set_value`: by the variable's type, an Integer given for a Real is
/// set as a Real).
fn named_value(p: &ParamSetting) -> Result<NamedValue, String> {
    match (p.var.ty, &p.value) {
        (ScalarType::Real, ParamValue::Real(x)) => Ok(NamedValue::Real(*x)),
        (ScalarType::Real, ParamValue::Integer(x)) => Ok(NamedValue::Real(*x as f64)),
        (ScalarType::Integer, ParamValue::Integer(x)) => i32::try_from(*x)
            .map(NamedValue::Integer)
            .map_err(|_| format!("`{}` = {x} does not fit a 32-bit Integer", p.var.name)),
        (ScalarType::Boolean, ParamValue::Boolean(x)) => Ok(NamedValue::Boolean(*x)),
        (ty, value) => Err(format!("value {value} does not fit variable `{}` of type {ty}", p.var.name)),
    }
}

/// The parameters of unit `M` as its FMU builds them from the values the plan sets on its
/// component, through the unit's variable table.
fn unit_params<M: Model>(plan: &SystemPlan) -> Result<<M::Vars as VarTable>::Params, Error> {
    let c = component::<M>(plan)?;
    let settings =
        c.parameters.iter().map(|p| Ok((p.var.name.as_str(), named_value(p)?))).collect::<Result<Vec<_>, String>>();
    settings
        .and_then(|s| params_from_named::<M>(&s))
        .map_err(|e| Error::Config(ConfigError(format!("the direct loop's parameters of `{}`: {e}", c.name))))
}

/// What the direct loop builds the units from.
struct DirectSetup {
    plant: PlantParams,
    sensors: SensorParams,
    gnc: GncParams,
    catalogue: Arc<Catalogue>,
}

/// The star tracker's geometry inputs from the plant's outputs (the default SSD's connections).
fn geometry(o: &PlantOutputs) -> StarGeometry {
    StarGeometry {
        r_n_m: o.r_n_m,
        v_n_m_s: o.v_n_m_s,
        omega_bn_b_rad_s: o.omega_bn_b_rad_s,
        sun_n: o.sun_n,
        moon_n: o.moon_n,
    }
}

/// The same loop calling the crates. `tick_ns`, `stop_tick` as in the plan (equal steps).
fn direct_loop(d: &DirectSetup, tick_ns: u64, stop_tick: u64) -> Result<(f64, FinalState), String> {
    let t0 = Instant::now();
    let mut plant = Plant::new(d.plant.clone()).map_err(|e| e.to_string())?;
    let SensorParams { mag, st, seed } = d.sensors.clone();
    let mut sensors = Sensors::new(mag, st, seed, d.catalogue.clone()).map_err(|e| e.to_string())?;
    let mut gnc = Gnc::new(d.gnc.clone()).map_err(|e| e.to_string())?;
    let time = |m: u64| ((m as u128 * tick_ns as u128) as f64) / 1e9;
    let h = tick_ns as f64 / 1e9;
    let mut o = plant.outputs();
    sensors.initial_sample_with(0.0, &o.a_bn, &o.b_b_t, &geometry(&o));
    let (mut mag_seq, mut st_seq) = (sensors.mag().seq, sensors.stars().seq);
    let out = gnc.initialize(0.0, &measurements(&sensors, &o, true, true));
    let mut cmd = PlantCommand { m_cmd_b_am2: out.m_cmd_b_am2, rw_torque_cmd_nm: out.rw_torque_cmd_nm };
    for m in 1..=stop_tick {
        let t = time(m - 1);
        plant.step(h, &cmd);
        o = plant.outputs();
        sensors.advance_with(t, t + h, &o.a_bn, &o.b_b_t, &geometry(&o));
        let (ms, ss) = (sensors.mag().seq, sensors.stars().seq);
        let meas = measurements(&sensors, &o, ms != mag_seq, ss != st_seq);
        mag_seq = ms;
        st_seq = ss;
        let out = gnc.step(t, h, &meas);
        cmd = PlantCommand { m_cmd_b_am2: out.m_cmd_b_am2, rw_torque_cmd_nm: out.rw_torque_cmd_nm };
        if m % 1000 == 0 {
            gnc.take_events();
            gnc.take_warnings();
        }
    }
    let w = plant.outputs();
    let fin = FinalState {
        omega_bn_b_rad_s: [w.omega_bn_b_rad_s.x, w.omega_bn_b_rad_s.y, w.omega_bn_b_rad_s.z],
        h_rw_nms: w.h_rw_nms,
        mode: gnc.outputs().mode as i32,
    };
    Ok((t0.elapsed().as_secs_f64(), fin))
}

/// A unit that does nothing but hold values: the scheduler's own cost, links included.
struct NullUnit {
    name: String,
    reals: Vec<f64>,
    ints: Vec<i32>,
    bools: Vec<bool>,
}

impl Unit for NullUnit {
    fn name(&self) -> &str {
        &self.name
    }
    fn enter_initialization(&mut self, _: f64, _: f64) -> Result<(), UnitError> {
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, h: f64) -> Result<(), UnitError> {
        self.reals[0] += h;
        Ok(())
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), UnitError> {
        held_get(&self.reals, vrs, out)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), UnitError> {
        held_set(&mut self.reals, vrs, values)
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), UnitError> {
        held_get(&self.ints, vrs, out)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), UnitError> {
        held_set(&mut self.ints, vrs, values)
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), UnitError> {
        held_get(&self.bools, vrs, out)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), UnitError> {
        held_set(&mut self.bools, vrs, values)
    }
    fn terminate(&mut self) -> Result<(), UnitError> {
        Ok(())
    }
}

/// The held values of the value references `vrs` (modulo the store's size).
fn held_get<T: Copy>(store: &[T], vrs: &[u32], out: &mut [T]) -> Result<(), UnitError> {
    for (o, &v) in out.iter_mut().zip(vrs) {
        *o = store[v as usize % store.len()];
    }
    Ok(())
}

/// Holds `values` at the value references `vrs` (modulo the store's size).
fn held_set<T: Copy>(store: &mut [T], vrs: &[u32], values: &[T]) -> Result<(), UnitError> {
    let n = store.len();
    for (x, &v) in values.iter().zip(vrs) {
        store[v as usize % n] = *x;
    }
    Ok(())
}

/// The scheduler alone over no-op units with the plan's links [s].
fn scheduler_only(plan: &SystemPlan) -> Result<f64, Error> {
    let mut units: Vec<NullUnit> = plan
        .components
        .iter()
        .map(|c| NullUnit { name: c.name.clone(), reals: vec![0.0; 128], ints: vec![0; 128], bools: vec![false; 128] })
        .collect();
    let t0 = Instant::now();
    let mut s = Scheduler::new(plan.schedule.clone()).map_err(Error::Run)?;
    s.run(&mut units, &mut NoObserver).map_err(|e| Error::Run(e.to_string()))?;
    std::hint::black_box(&units);
    Ok(t0.elapsed().as_secs_f64())
}

fn stats(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2])
}

/// Runs both loops `repeat` times and prints the comparison.
fn bench(a: &BenchArgs, plan: &SystemPlan, mp: Option<&MetricsPlan>) -> Result<(), Error> {
    let s = &plan.schedule;
    if s.periods.iter().any(|&p| p != 1) || plan.components.len() != 3 {
        return Err(Error::Config(ConfigError(
            "adcs bench compares the default system at equal steps (plant, sensors, gnc)".into(),
        )));
    }
    let cat_path = component::<SensorsFmu>(plan)?.fmu.unpacked_dir().join("resources").join(CATALOGUE_RESOURCE_NAME);
    let setup = DirectSetup {
        plant: unit_params::<PlantFmu>(plan)?,
        sensors: unit_params::<SensorsFmu>(plan)?,
        gnc: unit_params::<GncFmu>(plan)?,
        catalogue: Arc::new(Catalogue::load(&cat_path).map_err(Error::Run)?),
    };
    let sim_s = s.time_s(s.stop_tick);
    let n = a.repeat.max(1);
    println!(
        "adcs bench: {sim_s} s of the default mission at {} s steps ({} steps), {n} repetitions",
        s.tick_s(),
        s.stop_tick
    );
    let (mut fmi, mut inst, mut direct) = (Vec::new(), Vec::new(), Vec::new());
    let mut fins = None;
    for k in 0..n {
        let (ti, tr, f1) = fmi_loop(plan, mp)?;
        let (td, f2) = direct_loop(&setup, s.tick_ns, s.stop_tick).map_err(Error::Run)?;
        eprintln!("  run {}: FMI {tr:.3} s (+ {ti:.3} s instantiation), direct {td:.3} s", k + 1);
        fmi.push(tr);
        inst.push(ti);
        direct.push(td);
        fins = Some((f1, f2));
    }
    let sched = (0..n).map(|_| scheduler_only(plan)).collect::<Result<Vec<f64>, _>>()?;
    let (sched_min, _) = stats(sched);
    let (fmi_min, fmi_med) = stats(fmi);
    let (inst_min, _) = stats(inst);
    let (d_min, d_med) = stats(direct);
    let overhead = fmi_min / d_min - 1.0;
    println!("  through the FMUs (initialise + steps): min {fmi_min:.3} s, median {fmi_med:.3} s; instantiation {inst_min:.3} s");
    println!("  calling the crates directly:          min {d_min:.3} s, median {d_med:.3} s");
    println!("  the scheduler alone (no-op units, the same links): min {sched_min:.3} s");
    println!("  FMI overhead (min/min − 1): {:.1} %", 100.0 * overhead);
    println!(
        "  goals: mission ≤ 0.3 s: {} ({fmi_min:.3} s); overhead ≤ 10 %: {} ({:.1} %)",
        if fmi_min <= 0.3 { "met" } else { "NOT met" },
        if overhead <= 0.10 { "met" } else { "NOT met" },
        100.0 * overhead
    );
    if let Some((f1, f2)) = fins {
        let same = f1 == f2;
        println!(
            "  final state, FMI vs direct: {} (ω = {:?} vs {:?}, h_rw = {} vs {}, mode {} vs {})",
            if same { "identical" } else { "DIFFERENT" },
            f1.omega_bn_b_rad_s,
            f2.omega_bn_b_rad_s,
            f1.h_rw_nms,
            f2.h_rw_nms,
            f1.mode,
            f2.mode
        );
    }
    Ok(())
}

/// `adcs bench`'s options, as a program of their own.
#[derive(Parser)]
#[command(
    name = "adcs bench",
    about = "Wall time of the 3-orbit mission through the FMUs, and of the same loop calling the unit crates directly"
)]
struct Cli {
    #[command(flatten)]
    args: BenchArgs,
}

fn main() -> std::process::ExitCode {
    let a = Cli::parse().args;
    // the embedded default system and scenario, as the direct loop reproduces them
    let sys = SystemArgs { set: a.set.clone(), fmu_dir: a.fmu_dir.clone(), stop: a.stop, ..SystemArgs::default() };
    match plan_of(&sys).and_then(|p| bench(&a, &p.system, p.metrics.as_ref().ok())) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("adcs: {e}");
            std::process::ExitCode::from(1)
        }
    }
}
