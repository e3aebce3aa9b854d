//! Monte Carlo campaigns through the CLI with the packaged FMUs (target/fmu/*.fmu): one process
//! and 3 shards merged give byte-identical summaries; run i is the same whatever the threads,
//! the number of runs or the order; `adcs run --case i` replays row i; failing runs are
//! recorded with their reasons and the campaign goes on; merges of the wrong shards are refused.
//! The small campaign is `tests/fixtures/mc_short.toml` (6 runs of 900 s).

mod common;
use common::*;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn campaign_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("fixtures").join("mc_short.toml")
}

fn mc(args: &[&str]) -> (String, String) {
    let o = run(args);
    let t = text(&o);
    assert!(o.status.success(), "adcs {args:?}\nstdout:\n{}\nstderr:\n{}", t.0, t.1);
    t
}

/// `adcs montecarlo` of the short campaign into `out`, with extra arguments.
fn campaign(out: &Path, extra: &[&str]) -> (String, String) {
    let dir = require_fmus();
    let (c, o, f) = (campaign_file(), out.to_str().unwrap().to_string(), dir.to_str().unwrap().to_string());
    let mut args = vec!["montecarlo", "--campaign", c.to_str().unwrap(), "--out", &o, "--fmu-dir", &f, "-q"];
    args.extend_from_slice(extra);
    let a: Vec<&str> = args.iter().map(|s| &**s).collect();
    mc(&a)
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn records(dir: &Path) -> Vec<Value> {
    read(&dir.join("runs.jsonl")).lines().map(|l| serde_json::from_str(l).unwrap()).collect()
}

/// Truth: the summary is a function of the runs only; one process and the 3 shards of the
/// same campaign merged give byte-identical summary.json, campaign.csv and runs.jsonl. The
/// summary itself: 6 runs, the 5 seed requirements and 7 goals, pooled figures over the
/// windows' samples (as many as the runs' window_samples add up to).
#[test]
fn one_process_equals_three_shards_merged() {
    let d = tempfile::tempdir().unwrap();
    let one = d.path().join("one");
    campaign(&one, &["--threads", "2"]);
    let mut shard_dirs = Vec::new();
    for k in 0..3 {
        let s = d.path().join(format!("shard{k}"));
        let (out, _) = campaign(&s, &["--runs", "6", "--shard", &format!("{k}/3"), "--threads", "1"]);
        assert!(!s.join("summary.json").exists(), "a shard writes no summary of its own");
        let recs = records(&s);
        assert_eq!(recs.len(), 2, "shard {k}/3 of 6 runs has runs {k} and {}", k + 3);
        assert_eq!(recs[0]["index"], k as u64);
        assert_eq!(recs[1]["index"], k as u64 + 3);
        assert!(out.is_empty(), "-q prints nothing: {out}");
        shard_dirs.push(s);
    }
    let merged = d.path().join("merged");
    let mut args = vec!["montecarlo".to_string(), "merge".into(), "--out".into(), merged.display().to_string()];
    // in another order: the merge does not depend on it
    for s in shard_dirs.iter().rev() {
        args.push(s.display().to_string());
    }
    let a: Vec<&str> = args.iter().map(|s| &**s).collect();
    let (out, _) = mc(&a);
    assert!(out.contains("Seed requirements at 99.73 %"), "{out}");
    for f in ["summary.json", "campaign.csv", "runs.jsonl"] {
        assert_eq!(read(&one.join(f)), read(&merged.join(f)), "{f} of one process and of the merged shards");
    }
    let s: Value = serde_json::from_str(&read(&one.join("summary.json"))).unwrap();
    assert_eq!(s["runs"]["total"], 6);
    assert_eq!(s["campaign"]["runs"], 6);
    assert_eq!(s["campaign"]["stop_time_s"], 900.0);
    assert_eq!(s["campaign"]["settling_time_s"], 100.0);
    assert_eq!(s["requirements"].as_array().unwrap().len(), 5);
    assert_eq!(s["goals"].as_array().unwrap().len(), 7);
    let recs = records(&one);
    let window: u64 =
        recs.iter().filter(|r| r["completed"] == true).map(|r| r["figures"]["window_samples"].as_u64().unwrap()).sum();
    assert!(window > 0, "the short campaign has evaluation windows");
    let figs = s["figures"].as_array().unwrap();
    let ape = figs.iter().find(|f| f["figure"] == "ape_p9973_deg").unwrap();
    assert_eq!(ape["over"], "samples");
    assert_eq!(ape["count"].as_u64().unwrap(), window, "every window sample of every run is pooled");
    // the pooled 3σ lies between the runs' own 3σ values, and the worst run has the largest
    // (a run without a window sample has no value of its own: the real tracker's outages can
    // keep a short run from its handover)
    let own: Vec<Option<f64>> = recs.iter().map(|r| r["figures"]["ape_p9973_deg"].as_f64()).collect();
    let p = ape["p9973"].as_f64().unwrap();
    let (lo, hi) = own.iter().flatten().fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(lo <= p && p <= hi * (1.0 + 1e-12), "{lo} ≤ {p} ≤ {hi}");
    let worst = ape["worst_run"].as_u64().unwrap() as usize;
    // the worst run is one without a value when there is one (it failed its window), else the largest
    let want = if own.contains(&None) { None } else { Some(hi) };
    assert_eq!(own[worst], want);
    // the pass rate is what the rows say
    let det = s["requirements"].as_array().unwrap().iter().find(|c| c["figure"] == "detumble_time_s").unwrap();
    let (h, rows) = csv_rows(&one.join("campaign.csv"));
    let col = h.iter().position(|c| c == "req:detumble_time_s").unwrap();
    let passing = rows.iter().filter(|r| r[col] == "1").count() as u64;
    assert_eq!(det["runs_pass"].as_u64().unwrap(), passing);
    for f in ["report.md", "plots/ape_p9973_deg.svg", "plots/detumble_time_s.svg", "plots/rw_h_max_abs_nms.svg"] {
        assert!(merged.join(f).is_file() && one.join(f).is_file(), "{f}");
    }
    let report = read(&one.join("report.md"));
    assert!(report.contains("Seed requirements at 99.73 % over the campaign, with the goals beside them"), "{report}");
}

fn csv_rows(p: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(p).unwrap();
    let h = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r.records().map(|x| x.unwrap().iter().map(String::from).collect()).collect();
    (h, rows)
}

/// Truth: run i is determined by (campaign seed, i) alone: the same records with 1, 2 and 3
/// threads, and in a campaign of 3 runs as in one of 6 (so neither the order, the number of
/// threads, nor N matters); another campaign seed changes the draws.
#[test]
fn run_i_is_the_same_whatever_the_threads() {
    let d = tempfile::tempdir().unwrap();
    let mut all = Vec::new();
    for t in ["1", "2", "3"] {
        let o = d.path().join(format!("t{t}"));
        campaign(&o, &["--threads", t, "--no-plots"]);
        all.push((read(&o.join("runs.jsonl")), read(&o.join("summary.json"))));
    }
    assert_eq!(all[0], all[1], "1 and 2 threads");
    assert_eq!(all[0], all[2], "1 and 3 threads");
    let three = d.path().join("three");
    campaign(&three, &["--runs", "3", "--threads", "2", "--no-plots"]);
    let six: Vec<Value> = all[0].0.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let first3 = records(&three);
    assert_eq!(first3.len(), 3);
    assert_eq!(&six[..3], &first3[..], "runs 0..2 of a 3-run campaign equal those of the 6-run campaign");
    // inputs differ from run to run, and every dispersed quantity moves
    let inputs: Vec<&Value> = six.iter().map(|r| &r["inputs"]).collect();
    for key in [
        "sensor_seed",
        "omega0_bn_b",
        "a0_bn",
        "j",
        "m_res_b",
        "orbit_nu0",
        "orbit_raan",
        "mtq_max",
        "rw_torque_max",
        "rw_h_max",
    ] {
        assert_ne!(inputs[0][key], inputs[1][key], "{key} is dispersed");
    }
    // another seed, other draws
    let other = d.path().join("c.toml");
    std::fs::write(&other, read(&campaign_file()).replace("seed = 7", "seed = 8")).unwrap();
    let o = d.path().join("seed8");
    let dir = require_fmus();
    mc(&[
        "montecarlo",
        "--campaign",
        other.to_str().unwrap(),
        "--runs",
        "1",
        "--out",
        o.to_str().unwrap(),
        "--fmu-dir",
        dir.to_str().unwrap(),
        "-q",
        "--no-plots",
    ]);
    assert_ne!(records(&o)[0]["inputs"], six[0]["inputs"]);
}

/// Truth: `adcs run --case i` replays run i bit for bit: its record (case.json) is the
/// campaign's line i of runs.jsonl, its metrics.json has the figures of row i of
/// campaign.csv, and it writes the full results and plots of a run.
#[test]
fn run_case_replays_the_campaign_row() {
    let d = tempfile::tempdir().unwrap();
    let one = d.path().join("one");
    campaign(&one, &["--threads", "2", "--no-plots"]);
    let recs = records(&one);
    let (h, rows) = csv_rows(&one.join("campaign.csv"));
    let dir = require_fmus();
    for i in [4usize, 1] {
        let out = d.path().join(format!("case{i}"));
        let (stdout, _) = mc(&[
            "run",
            "--case",
            &i.to_string(),
            "--campaign",
            campaign_file().to_str().unwrap(),
            "--fmu-dir",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "-q",
        ]);
        assert!(stdout.contains(&format!("run {i}: ")), "{stdout}");
        let case: Value = serde_json::from_str(&read(&out.join("case.json"))).unwrap();
        assert_eq!(case["record"], recs[i], "case.json of run {i} is line {i} of runs.jsonl");
        let m: Value = serde_json::from_str(&read(&out.join("metrics.json"))).unwrap();
        for key in [
            "detumble_time_s",
            "handover_time_s",
            "ape_p9973_deg",
            "rpe_p9973_deg_s",
            "ad_error_p9973_deg",
            "rate_error_p9973_rad_s",
            "rw_h_max_abs_nms",
            "mtq_saturated_fraction",
        ] {
            let col = h.iter().position(|c| c == key).unwrap();
            let row: Option<f64> = (!rows[i][col].is_empty()).then(|| rows[i][col].parse().unwrap());
            assert_eq!(m[key].as_f64(), row, "run {i}: {key} of metrics.json and of campaign.csv");
        }
        assert!(out.join("results.csv").is_file());
        for p in ["omega_norm", "pointing_errors", "magnetorquers", "wheel", "mode"] {
            assert!(out.join("plots").join(format!("{p}.svg")).is_file(), "{p}");
        }
        let report = read(&out.join("report.md"));
        assert!(report.contains("(campaign case)"), "the report says which values the case set");
    }
    // --case replays the campaign as it is: no other scenario or overrides
    let o = run(&["run", "--case", "1", "--stop", "10", "--out", d.path().join("x").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{:?}", text(&o));
}

/// Truth: failing runs are recorded as failed with their reason, and the campaign goes on:
/// a magnetorquer limit dispersed below zero is refused by the plant (an FMU error at
/// initialisation), a tip-off rate above 0.05 rad/s never detumbles in a 300 s run; every
/// other run is ok. Which run fails and why follows from its recorded inputs.
#[test]
fn failing_runs_are_recorded_and_the_campaign_goes_on() {
    let d = tempfile::tempdir().unwrap();
    let f = d.path().join("failing.toml");
    std::fs::write(
        &f,
        r#"
name = "failing"
seed = 11
runs = 10
stop_time_s = 300.0
settling_time_s = 50.0
[dispersions.initial_rate]
distribution = "uniform_direction"
magnitude_min = 0.0
magnitude_max = 0.1
[dispersions.mtq_max]
distribution = "uniform"
min = -15.0
max = 45.0
"#,
    )
    .unwrap();
    let out = d.path().join("out");
    let dir = require_fmus();
    let o = run(&[
        "montecarlo",
        "--campaign",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--fmu-dir",
        dir.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "a campaign with failed runs completes\n{stdout}\n{stderr}");
    let recs = records(&out);
    assert_eq!(recs.len(), 10);
    let (mut refused, mut tumbling, mut ok) = (0, 0, 0);
    for r in &recs {
        let mtq = r["inputs"]["mtq_max"].as_f64().unwrap();
        let w = r["inputs"]["omega0_bn_b"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap().powi(2))
            .sum::<f64>()
            .sqrt();
        let reason = r["reason"].as_str().unwrap_or("");
        if mtq <= 0.0 {
            refused += 1;
            assert_eq!(r["status"], "failed", "{r}");
            assert_eq!(r["completed"], false);
            assert!(reason.contains("unit `plant`") && reason.contains("mtq_max"), "{reason}");
        } else if w > 0.05 {
            tumbling += 1;
            assert_eq!(r["status"], "failed", "{r}");
            assert_eq!(r["completed"], true);
            assert!(reason.starts_with("never detumbled"), "{reason}");
        } else {
            ok += 1;
            assert_eq!(r["status"], "ok", "{r}");
        }
    }
    assert!(refused > 0 && tumbling > 0 && ok > 0, "each kind of run: {refused} refused, {tumbling} tumbling, {ok} ok");
    let s: Value = serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    assert_eq!(s["runs"]["failed"].as_u64().unwrap(), (refused + tumbling) as u64);
    assert_eq!(s["runs"]["failed_runs"].as_array().unwrap().len(), refused + tumbling);
    let det = s["requirements"].as_array().unwrap().iter().find(|c| c["figure"] == "detumble_time_s").unwrap();
    assert_eq!(det["pass"], false, "{det}");
    assert_eq!(det["runs_pass"].as_u64().unwrap(), ok as u64);
    let fig = s["figures"].as_array().unwrap().iter().find(|f| f["figure"] == "detumble_time_s").unwrap();
    let worst = fig["worst_run"].as_u64().unwrap() as usize;
    assert_eq!(recs[worst]["status"], "failed", "the worst run is a run that never reached the figure");
    let (h, rows) = csv_rows(&out.join("campaign.csv"));
    let st = h.iter().position(|c| c == "status").unwrap();
    let rs = h.iter().position(|c| c == "reason").unwrap();
    assert_eq!(rows.iter().filter(|r| r[st] == "failed").count(), refused + tumbling);
    assert!(rows.iter().filter(|r| r[st] == "failed").all(|r| !r[rs].is_empty()), "every failed row says why");
    assert!(read(&out.join("report.md")).contains("## Failed runs"));
}

/// Truth: the merge refuses shards of different campaigns, a missing shard and a shard given
/// twice, each with its reason.
#[test]
fn wrong_merges_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let dir = require_fmus();
    let mut shards = Vec::new();
    for k in 0..2 {
        let s = d.path().join(format!("s{k}"));
        campaign(&s, &["--runs", "4", "--shard", &format!("{k}/2"), "--threads", "1"]);
        shards.push(s.display().to_string());
    }
    let other_file = d.path().join("other.toml");
    std::fs::write(&other_file, read(&campaign_file()).replace("seed = 7", "seed = 9")).unwrap();
    let other = d.path().join("other");
    mc(&[
        "montecarlo",
        "--campaign",
        other_file.to_str().unwrap(),
        "--runs",
        "4",
        "--shard",
        "1/2",
        "--out",
        other.to_str().unwrap(),
        "--fmu-dir",
        dir.to_str().unwrap(),
        "-q",
    ]);
    let out = d.path().join("m").display().to_string();
    let merge = |dirs: &[&str]| {
        let mut a = vec!["montecarlo", "merge", "--out", &out];
        a.extend_from_slice(dirs);
        let o = run(&a);
        assert_eq!(o.status.code(), Some(1), "{:?}", text(&o));
        text(&o).1
    };
    let e = merge(&[&shards[0], other.to_str().unwrap()]);
    assert!(e.contains("different campaigns") && e.contains("seed"), "{e}");
    let e = merge(&[&shards[0]]);
    assert!(e.contains("2 of the campaign's 4 runs are in none of the shards"), "{e}");
    let e = merge(&[&shards[0], &shards[1], &shards[1]]);
    assert!(e.contains("is in both"), "{e}");
    let o = run(&["montecarlo", "--runs", "4", "--shard", "3/3", "--out", &out]);
    assert_eq!(o.status.code(), Some(2), "{:?}", text(&o));
}
