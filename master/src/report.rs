//! The files of a run: `metrics.json`, `report.md`, `log.txt` and the plots, and the summary
//! printed on the terminal.

use crate::figures::Check;
use crate::figures::Figure;
pub use crate::format::num;
use crate::metrics::{Figures, MetricSettings, P_3SIGMA};
use crate::mission::{MissionPlan, RunReport};
use cosim::system::SystemPlan;
use cosim::system::ValueOrigin;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn with_unit(x: Option<f64>, unit: &str, orbit_s: Option<f64>) -> String {
    match x {
        None => "—".into(),
        Some(v) => {
            let mut s = format!("{} {unit}", num(v));
            if let (Some(t), "s") = (orbit_s, unit) {
                s.push_str(&format!(" ({} orbit)", num(v / t)));
            }
            s
        }
    }
}

fn check_json(c: &Check) -> Value {
    json!({
        "description": c.description,
        "limit": c.limit,
        "bound": c.bound,
        "value": c.value,
        "unit": c.unit,
        "pass": c.pass,
        "note": c.note,
    })
}

/// `metrics.json` (the keys of ICD.md "Mission figures", and more).
pub fn metrics_json(mission: &MissionPlan, r: &RunReport) -> Value {
    let plan = &mission.system;
    let f = r.figures.as_ref();
    let s = r.settings.as_ref();
    let g = |k: fn(&Figures) -> Option<f64>| f.and_then(k);
    let orbits = |x: Option<f64>| x.zip(s).map(|(v, s)| v / s.orbit_period_s);
    let reqs: serde_json::Map<String, Value> =
        r.requirements.iter().map(|c| (c.figure.to_string(), check_json(c))).collect();
    let goals: serde_json::Map<String, Value> = r.goals.iter().map(|c| (c.figure.to_string(), check_json(c))).collect();
    let mut m = json!({
        "completed": r.completed,
        "error": r.failure.as_ref().map(|x| x.message.clone()),
        "system": plan.ssd_label,
        "scenario": plan.scenario.description,
        "seed": plan.scenario.seed,
        "stop_time_s": plan.scenario.stop_time_s,
        "sim_time_s": r.sim_time_s,
        "wall_time_s": r.wall_time_s,
        "detumble_time_orbits": orbits(f.and_then(|f| Figure::DetumbleTime.of(f))),
        "handover_time_orbits": orbits(f.and_then(|f| Figure::HandoverTime.of(f))),
        "orbit_period_s": s.map(|s| s.orbit_period_s),
        "settling_time_s": s.map(|s| s.settling_time_s),
        "percentile": P_3SIGMA,
        "evaluation_window": {
            "start_s": f.and_then(|f| f.window_start_s),
            "end_s": r.sim_time_s,
            "samples": f.map(|f| f.window_samples),
            "pointing_fraction": f.and_then(|f| f.window_pointing_fraction),
            "note": f.and_then(|f| f.window_note.clone()),
        },
        "maxima": {
            "ape_max_deg": g(|f| f.ape_max_deg),
            "rpe_max_deg_s": g(|f| f.rpe_max_deg_s),
            "ad_error_max_deg": g(|f| f.ad_error_max_deg),
            "rate_error_max_rad_s": g(|f| f.rate_error_max_rad_s),
        },
        "limits": {
            "mtq_max_am2": s.map(|s| s.mtq_max_am2),
            "rw_h_limit_nms": s.map(|s| s.rw_h_limit_nms),
            "detumble_rate_rad_s": s.map(|s| s.detumble_rate_rad_s),
            "handover_rate_rad_s": s.map(|s| s.handover_rate_rad_s),
        },
        "samples": r.trajectory.len(),
        // the star tracker's availability: the share of the samples in each st_status (issue 17)
        "tracker_status_fraction": f.and_then(|f| f.tracker_status_fraction).map(|fr| {
            crate::metrics::TRACKER_STATUS_NAMES
                .iter()
                .zip(fr)
                .enumerate()
                .map(|(code, (name, x))| json!({"st_status": code, "meaning": name, "fraction": x}))
                .collect::<Vec<_>>()
        }),
        "metrics_available": r.figures.is_some(),
        "metrics_note": r.metrics_note,
        "requirements_pass": r.requirements_pass(),
        "requirements": reqs,
        "goals": goals,
    });
    // every figure of the table, by its key
    let top = m.as_object_mut().expect("an object");
    for fig in Figure::ALL {
        top.insert(fig.key().into(), json!(f.and_then(|f| fig.of(f))));
    }
    m
}

fn table(out: &mut String, checks: &[Check], s: Option<&MetricSettings>, head: [&str; 4]) {
    let orbit = s.map(|s| s.orbit_period_s);
    let _ = writeln!(out, "| {} | {} | {} | {} |", head[0], head[1], head[2], head[3]);
    let _ = writeln!(out, "| --- | --- | --- | --- |");
    for c in checks {
        let value = match (&c.value, &c.note) {
            (Some(_), None) => with_unit(c.value, c.unit, orbit),
            (_, Some(n)) => format!("{} ({n})", with_unit(c.value, c.unit, orbit)),
            (None, None) => "—".into(),
        };
        let _ = writeln!(
            out,
            "| {} | {} {} | {} | {} |",
            c.description.replace('|', "\\|"),
            c.bound.symbol(),
            with_unit(Some(c.limit), c.unit, orbit),
            value,
            if c.pass { "pass" } else { "**FAIL**" }
        );
    }
}

/// `report.md`, section by section.
pub fn report_md(mission: &MissionPlan, r: &RunReport, plots: &[PathBuf]) -> String {
    let mut o = String::new();
    run_status(&mut o, r);
    system_section(&mut o, &mission.system);
    match (&r.figures, r.settings.as_ref()) {
        (Some(f), Some(s)) => {
            let _ = writeln!(o, "\n## Requirements (seed, MISSION.md)\n");
            table(&mut o, &r.requirements, Some(s), ["requirement", "limit", "value", "result"]);
            let _ = writeln!(o, "\n## Goals on the default scenario (MISSION.md)\n");
            table(&mut o, &r.goals, Some(s), ["goal", "limit", "reached", "result"]);
            further_figures(&mut o, r, f, s);
            tracker_availability(&mut o, f);
            definitions(&mut o, r);
        }
        _ => {
            let _ = writeln!(
                o,
                "\n## Mission figures\n\nNot computed: {}.",
                r.metrics_note.as_deref().unwrap_or("unknown reason")
            );
        }
    }
    if !plots.is_empty() {
        let _ = writeln!(o, "\n## Plots\n");
        for p in plots {
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let _ = writeln!(o, "![{name}](plots/{name})\n");
        }
    }
    o
}

/// The title and whether the run completed.
fn run_status(o: &mut String, r: &RunReport) {
    let _ = writeln!(o, "# ADCS co-simulation report\n");
    match &r.failure {
        None => {
            let _ = writeln!(
                o,
                "Run **completed**: {} s simulated in {} s of wall time.\n",
                num(r.sim_time_s),
                num(r.wall_time_s)
            );
        }
        Some(f) => {
            let _ = writeln!(
                o,
                "Run **FAILED** at t = {} s (unit `{}`); the figures below use the samples up to there.\n",
                num(f.time_s),
                f.unit
            );
            let _ = writeln!(o, "```\n{}\n```\n", f.message);
        }
    }
}

/// The system: components, FMUs, steps, parameter values and the coupling.
fn system_section(o: &mut String, plan: &SystemPlan) {
    let _ = writeln!(o, "- System: {} ({}), {} connections", plan.name, plan.ssd_label, plan.connection_count);
    if let Some(d) = &plan.scenario.description {
        let _ = writeln!(o, "- Scenario: {d}");
    }
    let _ = writeln!(
        o,
        "- Stop time {} s, tick {} s, seed {}",
        num(plan.schedule.time_s(plan.schedule.stop_tick)),
        num(plan.schedule.tick_s()),
        plan.scenario.seed.map_or("none".into(), |s| s.to_string())
    );
    let order: Vec<&str> = plan.schedule.order.iter().map(|&k| plan.components[k].name.as_str()).collect();
    let _ = writeln!(
        o,
        "- Coupling (Gauss–Seidel, integer ticks): {}; each unit steps with its sources' latest outputs, so the \
         sensors see the plant at the end of their step and the GNC the measurements at the end of its step; the \
         GNC's command, computed from the measurements at t, is held on the plant over its next step [t, t + h] \
         (one step in the schedule, no transport delay beyond the zero-order hold)",
        order.join(" → ")
    );
    let _ = writeln!(
        o,
        "\n| component | FMU | step | parameters set (SSD, scenario, --set, seed) |\n| --- | --- | --- | --- |"
    );
    for c in &plan.components {
        let ps: Vec<String> = c
            .parameters
            .iter()
            .map(|p| {
                let tag = match p.origin {
                    ValueOrigin::Ssd => "",
                    ValueOrigin::Scenario => " (scenario)",
                    ValueOrigin::CommandLine => " (--set)",
                    ValueOrigin::Seed => " (seed)",
                    ValueOrigin::Campaign => " (campaign case)",
                };
                format!("`{}` = {}{tag}", p.var.name, p.value)
            })
            .collect();
        let _ = writeln!(
            o,
            "| {} | {} | {} s | {} |",
            c.name,
            c.fmu.path.display(),
            num(c.step_s),
            if ps.is_empty() { "—".into() } else { ps.join(", ") }
        );
    }
    if !plan.unconnected_inputs.is_empty() {
        let _ =
            writeln!(o, "\nUnconnected inputs (they keep their start values): {}", plan.unconnected_inputs.join(", "));
    }
}

/// The figures beside the requirements and goals: times, window, maxima, actuators.
fn further_figures(o: &mut String, r: &RunReport, f: &Figures, s: &MetricSettings) {
    let _ = writeln!(o, "\n## Further figures\n");
    let _ = writeln!(o, "- Orbital period {} s (from the plant's `orbit_a`)", num(s.orbit_period_s));
    if f.start_time_s != 0.0 {
        let _ =
            writeln!(o, "- The run starts at t = {} s; the times below are counted from there", num(f.start_time_s));
    }
    let _ = writeln!(
        o,
        "- Detumbling (true ‖ω‖ ≤ {} rad/s): {}",
        num(s.detumble_rate_rad_s),
        with_unit(f.detumble_time_s, "s", Some(s.orbit_period_s))
    );
    let _ =
        writeln!(o, "- Handover (GNC mode POINTING): {}", with_unit(f.handover_time_s, "s", Some(s.orbit_period_s)));
    let _ = writeln!(
        o,
        "- Evaluation window: from handover + settling time {} s = {} to {} s: {} samples, {} of them in POINTING{}",
        num(s.settling_time_s),
        with_unit(f.window_start_s, "s", None),
        num(r.sim_time_s),
        f.window_samples,
        f.window_pointing_fraction.map_or("—".into(), |x| format!("{}%", num(100.0 * x))),
        f.window_note.as_ref().map_or(String::new(), |n| format!(" — {n}"))
    );
    let settled = match (f.ape_settled_time_s, f.window_start_s) {
        (Some(ts), Some(w)) if ts <= w => format!("{} s, before the window starts: the settling time covers the acquisition slew", num(ts)),
        (Some(ts), Some(_)) => format!("{} s, **after** the window starts: the window includes the acquisition slew (settling time too short for this run)", num(ts)),
        (None, Some(_)) => "never until the end of the run".into(),
        _ => "—".into(),
    };
    let _ = writeln!(
        o,
        "- After the handover, the APE stays below {} deg from t = {settled}",
        num(crate::metrics::APE_REQUIREMENT_DEG)
    );
    let _ = writeln!(
        o,
        "- Maxima in the window: APE {}, RPE {}, determination error {}, rate error {}",
        with_unit(f.ape_max_deg, "deg", None),
        with_unit(f.rpe_max_deg_s, "deg/s", None),
        with_unit(f.ad_error_max_deg, "deg", None),
        with_unit(f.rate_error_max_rad_s, "rad/s", None)
    );
    let _ = writeln!(
        o,
        "- Wheel: max |h_rw| = {} (limit {} N m s)",
        with_unit(f.rw_h_max_abs_nms, "N m s", None),
        num(s.rw_h_limit_nms)
    );
    let _ = writeln!(
        o,
        "- Magnetorquers: at their ±{} A m² limit (any axis) in {} of the samples of the whole run",
        num(s.mtq_max_am2),
        f.mtq_saturated_fraction.map_or("—".into(), |x| format!("{}%", num(100.0 * x)))
    );
}

/// The star tracker's availability: the share of the run's samples in each `st_status`.
fn tracker_availability(o: &mut String, f: &Figures) {
    let Some(frac) = f.tracker_status_fraction else { return };
    let _ = writeln!(o, "\n## Star tracker availability\n");
    let _ = writeln!(
        o,
        "Share of the samples of the whole run in each `st_status` of the tracker (plot `star_tracker.svg`); \
         the head outputs stars only while tracking (0).\n"
    );
    let _ = writeln!(o, "| st_status | meaning | share of the run |");
    let _ = writeln!(o, "| --- | --- | --- |");
    for (code, (name, x)) in crate::metrics::TRACKER_STATUS_NAMES.iter().zip(frac).enumerate() {
        let _ = writeln!(o, "| {code} | {name} | {}% |", num(100.0 * x));
    }
}

/// How the figures are defined.
fn definitions(o: &mut String, r: &RunReport) {
    let _ = writeln!(o, "\n## Definitions\n");
    let _ = writeln!(
        o,
        "- Figures are computed from the truth the run recorded: the plant's `A_BN`, `omega_BN_B`, `h_rw`, `m_applied` and \
         the GNC's `A_BN_est`, `omega_BN_B_est`, `mode`, sampled at every common communication point ({} samples).",
        r.trajectory.len()
    );
    let _ = writeln!(o, "- APE: principal angle between the true A_BN and the GNC's A_BN_target (identity by default); RPE: the true ‖ω‖ in deg/s; determination error: principal angle between A_BN_est and A_BN; rate error: ‖ω_est − ω‖.");
    let _ = writeln!(o, "- Principal angle θ of R = A₁A₂ᵀ: atan2(‖vee(R − Rᵀ)‖/2, (tr R − 1)/2), exact near 0 and π.");
    let _ = writeln!(o, "- 3σ: the {}th percentile of the window's samples, linear interpolation between closest ranks (Hyndman & Fan type 7, numpy's default).", num(100.0 * P_3SIGMA));
    let _ =
        writeln!(o, "- The pointing figures fail when there is no handover or no sample after handover + settling.");
}

/// The requirement and goal tables as plain text for the terminal.
pub fn summary_text(r: &RunReport) -> String {
    let mut o = String::new();
    let orbit = r.settings.as_ref().map(|s| s.orbit_period_s);
    let rows = |title: &str, checks: &[Check], o: &mut String| {
        if checks.is_empty() {
            return;
        }
        let _ = writeln!(o, "{title}");
        let w = checks.iter().map(|c| c.description.chars().count()).max().unwrap_or(10);
        for c in checks {
            let value = with_unit(c.value, c.unit, orbit);
            let limit = format!("{} {}", c.bound.symbol(), with_unit(Some(c.limit), c.unit, orbit));
            let pad = w - c.description.chars().count();
            let _ = writeln!(
                o,
                "  {}{}  {:<28}  {:<28}  {}{}",
                c.description,
                " ".repeat(pad),
                value,
                limit,
                if c.pass { "pass" } else { "FAIL" },
                c.note.as_ref().map_or(String::new(), |n| format!("  ({n})"))
            );
        }
    };
    rows("Requirements (seed):", &r.requirements, &mut o);
    rows("Goals:", &r.goals, &mut o);
    if let Some(n) = &r.metrics_note {
        let _ = writeln!(o, "Mission figures not computed: {n}");
    }
    o
}

/// Writes metrics.json, report.md, log.txt and (if asked) the plots into `dir`.
pub fn write_all(dir: &Path, plan: &MissionPlan, r: &RunReport, plots: bool) -> Result<Vec<PathBuf>, crate::Error> {
    let io = |p: &Path, e: std::io::Error| crate::Error::Io(format!("cannot write {}: {e}", p.display()));
    let mut files = Vec::new();
    let mut plot_files = Vec::new();
    if plots && r.figures.is_some() {
        let pd = dir.join("plots");
        std::fs::create_dir_all(&pd).map_err(|e| io(&pd, e))?;
        plot_files = crate::plots::mission_plots(&pd, r).map_err(crate::Error::Io)?;
    }
    let mj = dir.join("metrics.json");
    let text = serde_json::to_string_pretty(&metrics_json(plan, r)).expect("JSON of plain values");
    std::fs::write(&mj, text + "\n").map_err(|e| io(&mj, e))?;
    files.push(mj);
    let md = dir.join("report.md");
    std::fs::write(&md, report_md(plan, r, &plot_files)).map_err(|e| io(&md, e))?;
    files.push(md);
    let lt = dir.join("log.txt");
    let log: String = r.log.iter().map(|l| format!("{l}\n")).collect();
    std::fs::write(&lt, log).map_err(|e| io(&lt, e))?;
    files.push(lt);
    files.extend(plot_files);
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn numbers() {
        assert_eq!(num(1234.5678), "1235");
        assert_eq!(num(0.0123456), "0.01235");
        assert_eq!(num(5.0), "5");
        assert_eq!(num(2.5e-6), "2.500e-6");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(17030.0), "17030");
    }
}
