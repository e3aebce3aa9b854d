//! `adcs-analyze`, run by `adcs analyze` (see `adcs_master::tools`): the linear design of the pointing loop (seed §7.1), per axis, from the GNC
//! crate's [`adcs_gnc::loop_analysis`]: Bode diagrams of L, S, T, a Nyquist diagram of L, and
//! the gain and phase margins and the bandwidth.
//!
//! The loop of one axis is the rigid body 1/(J s²) under the PD kp + kd s, with the zero-order
//! hold of the GNC's communication step T and a pure delay d. With the master's default
//! order (plant → sensors → GNC) the command computed from the measurements at t is applied
//! from t: d = 0 and the ZOH alone adds its lag of T/2 (`--delay` changes d; the table also
//! shows d = T, a full step, for comparison).

use adcs_gnc::{loop_analysis, GncParams, LoopAnalysis};
use adcs_master::plots::{svg, Axis, Panel, Series, COLORS, GREY, RED};
use adcs_master::report::num;
use adcs_master::tools::AnalyzeArgs;
use adcs_master::Error;
use clap::Parser;
use cosim::scenario::{expand_value, parse_set};
use cosim::ssp::ParamValue;
use serde_json::json;
use std::fmt::Write as _;

/// Per-axis values: inertia, kp, kd.
type AxisValues = ([f64; 3], [f64; 3], [f64; 3]);

/// Inertia per axis and PD gains: the GNC's defaults, then the overrides.
fn gains(a: &AnalyzeArgs) -> Result<AxisValues, String> {
    let p = GncParams::default();
    let mut j = [p.inertia_b_kg_m2[(0, 0)], p.inertia_b_kg_m2[(1, 1)], p.inertia_b_kg_m2[(2, 2)]];
    let mut kp = [p.kp.x, p.kp.y, p.kp.z];
    let mut kd = [p.kd.x, p.kd.y, p.kd.z];
    for s in &a.set {
        let (comp, var, value) = parse_set(s)?;
        if comp != "gnc" {
            return Err(format!("--set {s}: adcs analyze takes gnc.kp, gnc.kd and gnc.J"));
        }
        for (name, v) in expand_value(&var, &value)? {
            let x = match v {
                ParamValue::Real(x) => x,
                ParamValue::Integer(x) => x as f64,
                _ => return Err(format!("--set {s}: `{name}` needs a number")),
            };
            let idx =
                |n: &str, base: &str| -> Option<usize> { (1..=3).find(|i| n == format!("{base}[{i}]")).map(|i| i - 1) };
            if let Some(i) = idx(&name, "kp") {
                kp[i] = x;
            } else if let Some(i) = idx(&name, "kd") {
                kd[i] = x;
            } else if let Some(i) = (1..=3).find(|i| name == format!("J[{i},{i}]")) {
                j[i - 1] = x;
            } else if name.starts_with("J[") {
                // products of inertia do not enter the single-axis design
            } else {
                return Err(format!("--set {s}: `{name}` is not kp[i], kd[i] or J[i,j]"));
            }
        }
    }
    for i in 0..3 {
        if !(j[i] > 0.0 && kp[i] > 0.0 && kd[i] > 0.0) {
            return Err(format!("axis {}: J = {}, kp = {}, kd = {}; all must be > 0", i + 1, j[i], kp[i], kd[i]));
        }
    }
    Ok((j, kp, kd))
}

fn unwrap_deg(l: &[num_complex::Complex64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(l.len());
    for z in l {
        let mut ph = z.arg().to_degrees();
        if let Some(&prev) = out.last() {
            while ph - prev > 180.0 {
                ph -= 360.0;
            }
            while ph - prev < -180.0 {
                ph += 360.0;
            }
        }
        out.push(ph);
    }
    out
}

fn db(z: &num_complex::Complex64) -> f64 {
    20.0 * z.norm().log10()
}

/// The Bode diagram of one axis: |L|, |S|, |T| in dB, and the phase of L.
fn bode_panels(i: usize, la: &LoopAnalysis, omegas: &[f64], w_min: f64, w_max: f64) -> [Panel; 2] {
    let pts =
        |v: &[num_complex::Complex64]| -> Vec<(f64, f64)> { omegas.iter().zip(v).map(|(w, z)| (*w, db(z))).collect() };
    let (ml, ms, mt) = (pts(&la.l), pts(&la.s), pts(&la.t));
    let mags: Vec<f64> = ml.iter().chain(&ms).chain(&mt).map(|p| p.1.clamp(-120.0, 160.0)).collect();
    let xw = Axis::log(w_min, w_max);
    let mut pm =
        Panel::new(&format!("axis {}: |L|, |S|, |T|", i + 1), "ω [rad/s]", "[dB]", xw, Axis::lin_fit(mags.iter()));
    pm.series.push(Series { label: "L".into(), points: ml, color: COLORS[0] });
    pm.series.push(Series { label: "S".into(), points: ms, color: COLORS[1] });
    pm.series.push(Series { label: "T".into(), points: mt, color: COLORS[2] });
    pm.hlines.push((0.0, String::new(), GREY));
    pm.vlines.push((la.crossover_rad_s, format!("crossover {} rad/s", num(la.crossover_rad_s)), GREY));
    let ph = unwrap_deg(&la.l);
    let mut pp = Panel::new(
        &format!("axis {}: phase of L (PM {} deg)", i + 1, num(la.phase_margin_deg)),
        "ω [rad/s]",
        "[deg]",
        xw,
        Axis::lin_fit(ph.iter().chain([-180.0].iter())),
    );
    pp.series.push(Series { label: "∠L".into(), points: omegas.iter().copied().zip(ph).collect(), color: COLORS[0] });
    pp.hlines.push((-180.0, "−180°".into(), RED));
    pp.vlines.push((la.crossover_rad_s, String::new(), GREY));
    [pm, pp]
}

/// The Nyquist diagram of L near −1, with the unit circle.
fn nyquist_panel(i: usize, la: &LoopAnalysis) -> Panel {
    let win = 3.0;
    let ny: Vec<(f64, f64)> =
        la.l.iter().map(|z| (z.re, z.im)).filter(|(x, y)| x.abs() <= win && y.abs() <= win).collect();
    let circle: Vec<(f64, f64)> = (0..=200)
        .map(|k| {
            let a = 2.0 * std::f64::consts::PI * k as f64 / 200.0;
            (a.cos(), a.sin())
        })
        .collect();
    let mirror: Vec<(f64, f64)> = ny.iter().map(|(x, y)| (*x, -*y)).collect();
    let mut pn = Panel::new(
        &format!(
            "axis {}: Nyquist of L (GM {} dB, PM {} deg)",
            i + 1,
            num(la.gain_margin_db),
            num(la.phase_margin_deg)
        ),
        "Re L",
        "Im L",
        Axis::lin(-win, win),
        Axis::lin(-win, win),
    );
    pn.series.push(Series { label: "L(jω), ω > 0".into(), points: ny, color: COLORS[0] });
    pn.series.push(Series { label: "ω < 0".into(), points: mirror, color: COLORS[5] });
    pn.series.push(Series { label: "unit circle".into(), points: circle, color: GREY });
    pn.marks.push((-1.0, 0.0, "−1".into(), RED));
    pn
}

/// One row of the margins, in the report's table and on the terminal: axis, [J, kp, kd, delay].
fn margins_row(md: &mut String, axis: usize, [j, kp, kd, d]: [f64; 4], l: &LoopAnalysis) {
    let _ = writeln!(
        md,
        "| {} | {} | {} | {} | {} | {} at {} | {} at {} | {} |",
        axis,
        num(j),
        num(kp),
        num(kd),
        num(d),
        num(l.gain_margin_db),
        num(l.phase_crossover_rad_s),
        num(l.phase_margin_deg),
        num(l.crossover_rad_s),
        num(l.bandwidth_rad_s)
    );
    println!(
        "{:<5} {:<8} {:<7} {:<7} {:<6} {:<21} {:<22} {}",
        axis,
        num(j),
        num(kp),
        num(kd),
        num(d),
        format!("{} @ {}", num(l.gain_margin_db), num(l.phase_crossover_rad_s)),
        format!("{} @ {}", num(l.phase_margin_deg), num(l.crossover_rad_s)),
        num(l.bandwidth_rad_s)
    );
}

/// Runs the analysis, writes the plots and tables, prints the margins.
fn analyze(a: &AnalyzeArgs) -> Result<(), Error> {
    let (j, kp, kd) = gains(a).map_err(Error::Run)?;
    let t = a.sample_time;
    if !(t > 0.0 && a.delay >= 0.0) {
        return Err(Error::Run(format!("sample time {t} s and delay {} s: need T > 0, d ≥ 0", a.delay)));
    }
    std::fs::create_dir_all(&a.out).map_err(|e| Error::Io(format!("cannot create {}: {e}", a.out.display())))?;
    let w_max = 0.999 * std::f64::consts::PI / t;
    let n = 800;
    let w_min = 1e-4;
    let omegas: Vec<f64> = (0..n).map(|k| w_min * (w_max / w_min).powf(k as f64 / (n - 1) as f64)).collect();
    let mut md = String::new();
    let _ = writeln!(md, "# Pointing loop: linear design per axis\n");
    let _ = writeln!(
        md,
        "Loop of one axis: L(s) = (kp + kd s) · ZOH(T) · e^(−s d) / (J s²), T = {} s, d = {} s (`adcs_gnc::linear`). \
         S = 1/(1 + L), T = L/(1 + L).\n",
        num(t),
        num(a.delay)
    );
    let _ = writeln!(md, "| axis | J [kg m²] | kp [N m/rad] | kd [N m s/rad] | delay [s] | gain margin [dB] at [rad/s] | phase margin [deg] at crossover [rad/s] | bandwidth of T [rad/s] |");
    let _ = writeln!(md, "| --- | --- | --- | --- | --- | --- | --- | --- |");
    let mut axes_json = Vec::new();
    let mut files = Vec::new();
    println!("axis  J        kp      kd      delay  GM [dB] @ w180        PM [deg] @ wc          bandwidth");
    for i in 0..3 {
        let la: LoopAnalysis = loop_analysis(j[i], kp[i], kd[i], t, a.delay, &omegas);
        let la_step = loop_analysis(j[i], kp[i], kd[i], t, a.delay + t, &[]);
        for (d, l) in [(a.delay, &la), (a.delay + t, &la_step)] {
            margins_row(&mut md, i + 1, [j[i], kp[i], kd[i], d], l);
        }
        axes_json.push(json!({
            "axis": i + 1, "inertia_kg_m2": j[i], "kp": kp[i], "kd": kd[i], "sample_time_s": t, "delay_s": a.delay,
            "gain_margin_db": la.gain_margin_db, "phase_crossover_rad_s": la.phase_crossover_rad_s,
            "phase_margin_deg": la.phase_margin_deg, "crossover_rad_s": la.crossover_rad_s, "bandwidth_rad_s": la.bandwidth_rad_s,
            "with_one_step_delay": {"delay_s": a.delay + t, "gain_margin_db": la_step.gain_margin_db, "phase_margin_deg": la_step.phase_margin_deg},
        }));
        let bode = bode_panels(i, &la, &omegas, w_min, w_max);
        files.push(svg(&a.out.join(format!("bode_axis{}.svg", i + 1)), (1000, 800), 2, 1, &bode).map_err(Error::Io)?);
        let pn = nyquist_panel(i, &la);
        files.push(svg(&a.out.join(format!("nyquist_axis{}.svg", i + 1)), (700, 700), 1, 1, &[pn]).map_err(Error::Io)?);
    }
    let _ = writeln!(
        md,
        "\nRows with delay = d + T show the margins if the command reached the plant one full step later.\n"
    );
    for f in &files {
        let name = f.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let _ = writeln!(md, "![{name}]({name})\n");
    }
    let mdp = a.out.join("analysis.md");
    std::fs::write(&mdp, md).map_err(|e| Error::Io(format!("cannot write {}: {e}", mdp.display())))?;
    let jp = a.out.join("analysis.json");
    let text = serde_json::to_string_pretty(&json!({ "axes": axes_json })).expect("plain JSON");
    std::fs::write(&jp, text + "\n").map_err(|e| Error::Io(format!("cannot write {}: {e}", jp.display())))?;
    println!(
        "report: {}   plots: bode_axis{{1,2,3}}.svg, nyquist_axis{{1,2,3}}.svg in {}",
        mdp.display(),
        a.out.display()
    );
    Ok(())
}

/// `adcs analyze`'s options, as a program of their own.
#[derive(Parser)]
#[command(
    name = "adcs analyze",
    about = "Linear design of the pointing loop: Bode of L, S, T and Nyquist per axis, with the margins"
)]
struct Cli {
    #[command(flatten)]
    args: AnalyzeArgs,
}

fn main() -> std::process::ExitCode {
    match analyze(&Cli::parse().args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("adcs: {e}");
            std::process::ExitCode::from(1)
        }
    }
}
