//! End to end through the CLI with the packaged FMUs (target/fmu/*.fmu, built by
//! scripts/build-fmus): these tests fail, with the reason, when the FMUs are missing.

mod common;
use common::*;
use serde_json::Value;

fn norm(r: &[f64], k: usize) -> f64 {
    (r[k] * r[k] + r[k + 1] * r[k + 1] + r[k + 2] * r[k + 2]).sqrt()
}

/// A short mission (0.3 orbit = 1700 s) of the embedded default system, found by the default
/// rule from master/ (no --fmu-dir): metrics.json has the ICD keys and the requirements, the
/// recorded variables are the scenario's, and the detumbling progresses.
#[test]
fn short_default_mission() {
    require_fmus();
    let out = tempfile::tempdir().unwrap();
    let o = run(&["run", "--stop", "1700", "--out", out.path().to_str().unwrap()]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "stdout:\n{stdout}\nstderr:\n{stderr}");
    assert!(stdout.contains("Requirements (seed):") && stdout.contains("report: "), "{stdout}");
    assert!(stderr.contains("order plant → sensors → gnc"), "{stderr}");

    let m: Value = serde_json::from_str(&std::fs::read_to_string(out.path().join("metrics.json")).unwrap()).unwrap();
    for key in [
        "detumble_time_s",
        "handover_time_s",
        "ape_p9973_deg",
        "rpe_p9973_deg_s",
        "ad_error_p9973_deg",
        "rate_error_p9973_rad_s",
        "rw_h_max_abs_nms",
        "mtq_saturated_fraction",
        "sim_time_s",
        "wall_time_s",
        "requirements",
        "goals",
        "settling_time_s",
    ] {
        assert!(m.get(key).is_some(), "metrics.json lacks `{key}`: {m}");
    }
    assert_eq!(m["completed"], true);
    assert_eq!(m["sim_time_s"], 1700.0);
    assert!(m["wall_time_s"].as_f64().unwrap() > 0.0);
    let reqs = m["requirements"].as_object().unwrap();
    assert_eq!(reqs.len(), 5);
    for (k, r) in reqs {
        for f in ["limit", "value", "pass", "description"] {
            assert!(r.get(f).is_some(), "requirement {k} lacks {f}");
        }
    }
    // 0.3 orbit: no handover yet, so the pointing requirements fail, honestly, with a note
    assert_eq!(reqs["ape_p9973_deg"]["pass"], false);
    assert!(reqs["ape_p9973_deg"]["note"].as_str().unwrap().contains("no handover"));
    assert!(m["rw_h_max_abs_nms"].as_f64().unwrap() >= 0.0);
    let sat = m["mtq_saturated_fraction"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&sat));

    let (h, rows) = read_csv(&out.path().join("results.csv"));
    let scenario: toml::Table = toml::from_str(include_str!("../systems/default.toml")).unwrap();
    let record: Vec<&str> = scenario["record"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    for r in &record {
        assert!(
            h.iter().any(|c| c == r || c.starts_with(&format!("{r}["))),
            "results.csv has no column for {r}: {h:?}"
        );
    }
    assert_eq!(h[0], "time");
    assert_eq!(h.len(), 1 + 3 + 9 + 1 + 3 + 1 + 3 + 1 + 1 + 1 + 3 + 1 + 9 + 3);
    assert_eq!(rows.len(), 1701, "one row per second, 0 to 1700 s");
    let w = h.iter().position(|c| c == "plant.omega_BN_B[1]").unwrap();
    let w0 = norm(&rows[0], w);
    let w1 = norm(rows.last().unwrap(), w);
    assert!((w0 - 0.08 * 3f64.sqrt()).abs() < 1e-12, "initial rate {w0}");
    assert!(w1 < 0.9 * w0, "detumbling progresses: ‖ω‖ from {w0} to {w1} rad/s in 1700 s");
    let mode = h.iter().position(|c| c == "gnc.mode").unwrap();
    assert!(rows.iter().all(|r| r[mode] == 1.0), "DETUMBLE all along");

    for p in ["omega_norm", "pointing_errors", "magnetorquers", "wheel", "mode"] {
        let f = out.path().join("plots").join(format!("{p}.svg"));
        assert!(std::fs::read_to_string(&f).unwrap().starts_with("<svg"), "{}", f.display());
    }
    let report = std::fs::read_to_string(out.path().join("report.md")).unwrap();
    assert!(report.contains("## Requirements (seed, MISSION.md)") && report.contains("## Goals"), "{report}");
    assert!(report.contains("settling time"), "the report states the settling time");
}

/// Truth: the same seed gives identical results; another seed changes the sensors' noise.
#[test]
fn runs_are_determined_by_their_seed() {
    let dir = require_fmus();
    let d = tempfile::tempdir().unwrap();
    let go = |name: &str, seed: &str| {
        let out = d.path().join(name);
        let o = run(&[
            "run",
            "--stop",
            "30",
            "--seed",
            seed,
            "-q",
            "--no-plots",
            "--fmu-dir",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{:?}", text(&o));
        std::fs::read_to_string(out.join("results.csv")).unwrap()
    };
    let a = go("a", "7");
    let b = go("b", "7");
    let c = go("c", "8");
    assert_eq!(a, b);
    assert_ne!(a, c);
}

/// The seed's e = 0.2 puts the perigee below the surface: the plant refuses it when it
/// initialises, and the master stops with the unit's own message.
#[test]
fn eccentricity_of_the_seed_is_refused_by_the_plant() {
    require_fmus();
    let out = tempfile::tempdir().unwrap();
    let o = run(&["run", "--set", "plant.orbit_e=0.2", "--out", out.path().to_str().unwrap(), "-q", "--no-plots"]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("t = 0 s: unit `plant`"), "{err}");
    assert!(err.contains("[plant] error:") && err.contains("orbit_e"), "{err}");
}

/// A .ssp archive in `d` with the SSD `ssd` (the default system's, FMU paths under
/// `resources/`) and our packaged FMUs.
fn user_ssp(d: &std::path::Path, fmus: &std::path::Path, ssd: &str) -> std::path::PathBuf {
    let ssd = ssd.replace("../../target/fmu/", "resources/");
    let mut entries: Vec<(String, Vec<u8>)> = vec![("SystemStructure.ssd".into(), ssd.into_bytes())];
    for u in UNITS {
        entries.push((format!("resources/{u}.fmu"), std::fs::read(fmus.join(format!("{u}.fmu"))).unwrap()));
    }
    let refs: Vec<(&str, &[u8])> = entries.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
    let ssp = d.join("mine.ssp");
    zip(&ssp, &refs);
    ssp
}

/// A user's own .ssp archive carrying the FMUs (here: ours) runs like the default system.
#[test]
fn a_user_ssp_archive() {
    let dir = require_fmus();
    let d = tempfile::tempdir().unwrap();
    let ssp = user_ssp(d.path(), &dir, &default_ssd());
    let out = d.path().join("out");
    let o = run(&["run", ssp.to_str().unwrap(), "--stop", "20", "-q", "--no-plots", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{:?}", text(&o));
    let (_, rows) = read_csv(&out.join("results.csv"));
    assert_eq!(rows.len(), 21);
}

/// The SSD's DefaultExperiment startTime is the units' startTime (it was ignored, and the run
/// started at 0): the samples start at 1000 s, the figures count from there (sim_time_s = 200 s
/// for a stop at 1200 s), and the report says where the run started.
#[test]
fn the_ssd_start_time_is_used() {
    let dir = require_fmus();
    let d = tempfile::tempdir().unwrap();
    let ssd = default_ssd();
    assert!(ssd.contains(r#"startTime="0""#));
    let ssp = user_ssp(d.path(), &dir, &ssd.replace(r#"startTime="0""#, r#"startTime="1000""#));
    let out = d.path().join("out");
    let o = run(&["run", ssp.to_str().unwrap(), "--stop", "1200", "-q", "--no-plots", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{:?}", text(&o));
    let (h, rows) = read_csv(&out.join("results.csv"));
    assert_eq!(h[0], "time");
    assert_eq!((rows[0][0], rows.last().unwrap()[0], rows.len()), (1000.0, 1200.0, 201));
    let m: Value = serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["sim_time_s"], 200.0);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("The run starts at t = 1000 s"), "{report}");
}

/// `adcs analyze` writes the Bode and Nyquist plots and the margins of every axis.
#[test]
fn analyze_writes_plots_and_margins() {
    let d = tempfile::tempdir().unwrap();
    let o = run(&["analyze", "--out", d.path().to_str().unwrap()]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    let j: Value = serde_json::from_str(&std::fs::read_to_string(d.path().join("analysis.json")).unwrap()).unwrap();
    let axes = j["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 3);
    for a in axes {
        assert!(a["phase_margin_deg"].as_f64().unwrap() > 30.0, "{a}");
        assert!(a["gain_margin_db"].as_f64().unwrap() > 6.0, "{a}");
    }
    for i in 1..=3 {
        assert!(d.path().join(format!("bode_axis{i}.svg")).is_file());
        assert!(d.path().join(format!("nyquist_axis{i}.svg")).is_file());
    }
}

/// `adcs bench`: the direct loop takes the plan's parameters, `--set` included, so both loops
/// end in the same state, with and without overrides, and the overrides change that state.
#[test]
fn bench_loops_agree_with_overrides() {
    require_fmus();
    let final_state = |set: &[&str]| {
        let o = run(&[&["bench", "--repeat", "1", "--stop", "50"], set].concat());
        let (out, err) = text(&o);
        assert!(o.status.success(), "{out}\n{err}");
        let line = out.lines().find(|l| l.contains("final state, FMI vs direct:")).unwrap_or_default().to_string();
        assert!(line.contains(": identical ("), "{out}");
        line
    };
    let defaults = final_state(&[]);
    let changed = final_state(&["--set", "plant.orbit_e=0.01", "--set", "gnc.kp=[0.05,0.05,0.2]"]);
    assert_ne!(defaults, changed);
}

/// Truth: the defaults are the real world (issue 16): the default run is, bit for bit, the run
/// with the real world's values set explicitly (IGRF-14 on the IERS Earth, the 30 nT
/// unmodelled field, the GNC's onboard IGRF-14 on the IERS Earth); the seed's world
/// (master/systems/seed.toml: the tilted dipole on the seed's Earth) flies other fields, so its
/// results differ. (That seed.toml is, bit for bit, the default world before issue 16 was
/// checked by hand against the build of 04182e6 when the defaults changed.)
#[test]
fn the_default_is_the_real_world_and_the_seed_world_is_selectable() {
    let dir = require_fmus();
    let d = tempfile::tempdir().unwrap();
    let go = |name: &str, scenario: Option<&str>, set: &[&str]| {
        let out = d.path().join(name);
        let mut args = vec!["run", "--stop", "30", "-q", "--no-plots", "--fmu-dir", dir.to_str().unwrap()];
        let path = scenario.map(|s| repo_root().join("master/systems").join(s));
        if let Some(p) = &path {
            args.extend(["--scenario", p.to_str().unwrap()]);
        }
        for s in set {
            args.extend(["--set", s]);
        }
        args.extend(["--out", out.to_str().unwrap()]);
        let o = run(&args);
        assert!(o.status.success(), "{:?}", text(&o));
        std::fs::read_to_string(out.join("results.csv")).unwrap()
    };
    let default = go("default", None, &[]);
    let real = [
        "plant.orbit_model=0",
        "plant.earth_orientation=1",
        "plant.field_model=2",
        "plant.field_degree=13",
        "plant.epoch_jd=2461034.5",
        "plant.field_unmodelled_sigma=3e-8",
        "plant.field_unmodelled_tau=600",
        "gnc.earth_orientation=1",
        "gnc.field_model=2",
        "gnc.field_degree=13",
        "gnc.epoch_jd=2461034.5",
    ];
    assert_eq!(go("real", None, &real), default);
    assert_ne!(go("seed", Some("seed.toml"), &[]), default);
}
