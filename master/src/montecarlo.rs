//! Monte Carlo campaigns: runs the cases of a [`Campaign`] in parallel (each with its own FMU
//! instances, in this process), records each run, and summarises the campaign; shards of a
//! campaign run anywhere and merge into the same summary, byte for byte.
//!
//! # Outputs of `adcs montecarlo --out DIR`
//! - `campaign.csv`: one row per run: index, status and reason, dispersed inputs, figures,
//!   requirement and goal flags;
//! - `runs.jsonl`: the same records in full (one JSON object per line, in index order);
//! - `samples.bin`: per run, the samples of the evaluation window of the four per-sample
//!   figures (APE, RPE, determination error, rate estimation error), sorted and stored
//!   losslessly (the f64 bit patterns, delta coded as LEB128 varints);
//! - `shard.json`: the campaign's identity, the shard, its wall time;
//! - and, for a whole campaign (no `--shard`, or after `merge`): `summary.json`, `report.md`,
//!   `plots/`.
//!
//! # Exact merge
//! The 99.73th percentile of a per-sample figure "over all runs and samples" is taken over the
//! pooled window samples of every completed run: no sketch, no approximation. A shard keeps
//! every such sample; the summary is always computed by [`summarize`] from the records and
//! samples read back from the shard folders (a one-process campaign is the shard 0/1 and is
//! summarised from its own files the same way). Nothing in `summary.json` depends on how the
//! runs were split (no paths, no times, no thread counts), so one process, shards merged and
//! the Dask driver give identical files.

use crate::campaign::{Campaign, CaseInputs, Nominal};
use crate::metrics::{self, Bound, Check, P_3SIGMA};
use crate::mission::{self, MissionPlan, RunOptions, RunReport};
use crate::plots::{self, Axis, Panel, Series, COLORS, GREY, RED};
use crate::report::num;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// The version of the shard files (shard.json, runs.jsonl, samples.bin).
pub const SHARD_FORMAT: &str = "adcs-montecarlo-shard/1";
const SAMPLES_MAGIC: &[u8; 8] = b"ADCSMC1\n";

/// The per-sample figures whose samples are pooled over the runs, in the samples' order.
pub const POOLED: [&str; 4] = ["ape_p9973_deg", "rpe_p9973_deg_s", "ad_error_p9973_deg", "rate_error_p9973_rad_s"];

/// Every figure of the summary: (key, unit, pooled over samples).
pub const FIGURES: [(&str, &str, bool); 9] = [
    ("detumble_time_s", "s", false),
    ("handover_time_s", "s", false),
    ("ape_p9973_deg", "deg", true),
    ("rpe_p9973_deg_s", "deg/s", true),
    ("ad_error_p9973_deg", "deg", true),
    ("rate_error_p9973_rad_s", "rad/s", true),
    ("rw_h_max_abs_nms", "N m s", false),
    ("mtq_saturated_fraction", "", false),
    ("ape_settled_time_s", "s", false),
];

fn io_err(p: &Path, e: impl std::fmt::Display) -> crate::Error {
    crate::Error::Io(format!("{}: {e}", p.display()))
}

// ---------------------------------------------------------------------------------------
// one run

/// A requirement or goal of one run, as recorded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckRecord {
    pub figure: String,
    pub description: String,
    pub unit: String,
    /// "<" or "<=".
    pub bound: String,
    pub limit: f64,
    pub value: Option<f64>,
    pub pass: bool,
}

impl CheckRecord {
    fn of(c: &Check) -> CheckRecord {
        CheckRecord {
            figure: c.figure.to_string(),
            description: c.description.clone(),
            unit: c.unit.to_string(),
            bound: match c.bound {
                Bound::Below => "<".into(),
                Bound::AtMost => "<=".into(),
            },
            limit: c.limit,
            value: c.value.filter(|v| v.is_finite()),
            pass: c.pass,
        }
    }
}

/// The figures of one run (None: not reached, no sample, or NaN).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunFigures {
    pub detumble_time_s: Option<f64>,
    pub handover_time_s: Option<f64>,
    pub ape_p9973_deg: Option<f64>,
    pub rpe_p9973_deg_s: Option<f64>,
    pub ad_error_p9973_deg: Option<f64>,
    pub rate_error_p9973_rad_s: Option<f64>,
    pub rw_h_max_abs_nms: Option<f64>,
    pub mtq_saturated_fraction: Option<f64>,
    pub ape_settled_time_s: Option<f64>,
    pub window_start_s: Option<f64>,
    pub window_samples: u64,
}

impl RunFigures {
    pub fn get(&self, key: &str) -> Option<f64> {
        match key {
            "detumble_time_s" => self.detumble_time_s,
            "handover_time_s" => self.handover_time_s,
            "ape_p9973_deg" => self.ape_p9973_deg,
            "rpe_p9973_deg_s" => self.rpe_p9973_deg_s,
            "ad_error_p9973_deg" => self.ad_error_p9973_deg,
            "rate_error_p9973_rad_s" => self.rate_error_p9973_rad_s,
            "rw_h_max_abs_nms" => self.rw_h_max_abs_nms,
            "mtq_saturated_fraction" => self.mtq_saturated_fraction,
            "ape_settled_time_s" => self.ape_settled_time_s,
            _ => None,
        }
    }
}

/// One run of a campaign.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub index: u64,
    /// "ok" or "failed".
    pub status: String,
    /// Why the run failed (the whole message).
    pub reason: Option<String>,
    /// The units reached the stop time.
    pub completed: bool,
    pub sim_time_s: f64,
    /// The dispersed inputs (None when they could not be drawn).
    pub inputs: Option<CaseInputs>,
    pub figures: RunFigures,
    pub requirements: Vec<CheckRecord>,
    pub goals: Vec<CheckRecord>,
}

impl RunRecord {
    pub fn ok(&self) -> bool {
        self.status == "ok"
    }

    /// The figure's value where it counts for the campaign: the run completed and has it.
    pub fn value(&self, key: &str) -> Option<f64> {
        if self.completed {
            self.figures.get(key).filter(|v| v.is_finite())
        } else {
            None
        }
    }

    fn failed(index: u64, inputs: Option<CaseInputs>, reason: String) -> RunRecord {
        RunRecord {
            index,
            status: "failed".into(),
            reason: Some(reason),
            completed: false,
            sim_time_s: 0.0,
            inputs,
            figures: RunFigures::default(),
            requirements: Vec::new(),
            goals: Vec::new(),
        }
    }
}

fn finite(x: Option<f64>) -> Option<f64> {
    x.filter(|v| v.is_finite())
}

/// The record of a finished run, and its window samples (APE, RPE, AD, rate error).
pub fn record_of(index: u64, inputs: Option<CaseInputs>, r: &RunReport) -> (RunRecord, [Vec<f64>; 4]) {
    let mut samples: [Vec<f64>; 4] = Default::default();
    let mut figures = RunFigures::default();
    if let Some(f) = &r.figures {
        figures = RunFigures {
            detumble_time_s: finite(f.detumble_time_s),
            handover_time_s: finite(f.handover_time_s),
            ape_p9973_deg: finite(f.ape_p9973_deg),
            rpe_p9973_deg_s: finite(f.rpe_p9973_deg_s),
            ad_error_p9973_deg: finite(f.ad_error_p9973_deg),
            rate_error_p9973_rad_s: finite(f.rate_error_p9973_rad_s),
            rw_h_max_abs_nms: finite(f.rw_h_max_abs_nms),
            mtq_saturated_fraction: finite(f.mtq_saturated_fraction),
            ape_settled_time_s: finite(f.ape_settled_time_s),
            window_start_s: finite(f.window_start_s),
            window_samples: f.window_samples as u64,
        };
    }
    if let (true, Some(s)) = (r.completed, &r.settings) {
        let (_, _, window) = metrics::evaluation_window(&r.trajectory, s);
        samples = metrics::window_samples(&r.trajectory, &window);
    }
    let end = r.trajectory.t_s.last().copied().unwrap_or(r.sim_time_s);
    let reason = if let Some(f) = &r.failure {
        Some(f.message.clone())
    } else if r.figures.is_none() {
        Some(format!("no mission figures: {}", r.metrics_note.as_deref().unwrap_or("unknown reason")))
    } else if figures.detumble_time_s.is_none() {
        let thr = r.settings.as_ref().map_or(0.05, |s| s.detumble_rate_rad_s);
        Some(format!("never detumbled: the true ‖ω‖ stayed above {thr} rad/s to the end of the run (t = {end} s)"))
    } else {
        None
    };
    let rec = RunRecord {
        index,
        status: if reason.is_none() { "ok".into() } else { "failed".into() },
        reason,
        completed: r.completed,
        sim_time_s: r.sim_time_s,
        inputs,
        figures,
        requirements: r.requirements.iter().map(CheckRecord::of).collect(),
        goals: r.goals.iter().map(CheckRecord::of).collect(),
    };
    (rec, samples)
}

/// The shared plan, the nominal values, and the campaign's identity.
pub struct Prepared {
    pub campaign: Campaign,
    pub base: MissionPlan,
    pub nominal: Nominal,
    pub identity: Identity,
}

/// Builds and checks the shared plan of a campaign (once).
pub fn prepare(campaign: Campaign, fmu_dir: Option<PathBuf>, runs: u64) -> Result<Prepared, crate::Error> {
    let base = campaign.base_plan(fmu_dir)?;
    if let Err(why) = &base.metrics {
        return Err(crate::Error::Run(format!(
            "a campaign needs the mission figures, which this system cannot give: {why}"
        )));
    }
    let nominal = campaign.nominal(&base)?;
    let identity = Identity::of(&campaign, &base, runs)?;
    Ok(Prepared { campaign, base, nominal, identity })
}

/// The plan and inputs of case `i`.
pub fn case_plan(p: &Prepared, i: u64) -> Result<(MissionPlan, CaseInputs), String> {
    let inputs = p.campaign.case(&p.nominal, i)?;
    let plan = p.campaign.apply(&p.base, &p.nominal, &inputs).map_err(|e| format!("refused: {e}"))?;
    Ok((plan, inputs))
}

/// Runs case `i` without files; any failure becomes a failed record.
pub fn run_case(p: &Prepared, i: u64) -> (RunRecord, [Vec<f64>; 4]) {
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let inputs = match p.campaign.case(&p.nominal, i) {
            Ok(x) => x,
            Err(m) => {
                return (RunRecord::failed(i, None, format!("the case could not be drawn: {m}")), Default::default())
            }
        };
        let plan = match p.campaign.apply(&p.base, &p.nominal, &inputs) {
            Ok(x) => x,
            Err(e) => return (RunRecord::failed(i, Some(inputs), format!("refused: {e}")), Default::default()),
        };
        match mission::run(&plan, &RunOptions::default()) {
            Ok(r) => record_of(i, Some(inputs), &r),
            Err(e) => (RunRecord::failed(i, Some(inputs), e.to_string()), Default::default()),
        }
    }));
    r.unwrap_or_else(|e| {
        let m = e
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "unknown".into());
        (RunRecord::failed(i, None, format!("the master panicked in this run: {m}")), Default::default())
    })
}

// ---------------------------------------------------------------------------------------
// identity

fn fnv1a64(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for b in p.iter() {
            h ^= *b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        // separate the parts
        h ^= 0xff;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FmuIdentity {
    pub component: String,
    pub file: String,
    pub fnv1a64: String,
}

/// What determines a campaign's runs: shards merge only when these are equal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Identity {
    pub name: String,
    pub description: String,
    pub seed: u64,
    pub runs: u64,
    /// FNV-1a 64 of the campaign, scenario and system texts.
    pub inputs_fnv1a64: String,
    pub fmus: Vec<FmuIdentity>,
    pub stop_time_s: f64,
    pub settling_time_s: f64,
    pub dispersions: serde_json::Value,
}

impl Identity {
    pub fn of(c: &Campaign, mission: &MissionPlan, runs: u64) -> Result<Identity, crate::Error> {
        let plan = &mission.system;
        let texts = c.identity_texts()?;
        let parts: Vec<&[u8]> = texts.iter().map(|(_, b)| b.as_slice()).collect();
        let mut fmus = Vec::new();
        for comp in &plan.components {
            let bytes = std::fs::read(&comp.fmu.path).map_err(|e| io_err(&comp.fmu.path, e))?;
            fmus.push(FmuIdentity {
                component: comp.name.clone(),
                file: comp.fmu.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default(),
                fnv1a64: format!("{:016x}", fnv1a64(&[&bytes])),
            });
        }
        Ok(Identity {
            name: c.name.clone(),
            description: c.description.clone(),
            seed: c.seed,
            runs,
            inputs_fnv1a64: format!("{:016x}", fnv1a64(&parts)),
            fmus,
            stop_time_s: plan.schedule.time_s(plan.schedule.stop_tick),
            settling_time_s: mission.config.settling_time_s,
            dispersions: serde_json::to_value(&c.dispersions).expect("plain values"),
        })
    }
}

// ---------------------------------------------------------------------------------------
// samples, losslessly

/// The f64 total order as an unsigned key (the order of `f64::total_cmp`).
fn key_of(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | (1 << 63)
    }
}

fn value_of(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

fn put_varint(out: &mut Vec<u8>, mut x: u64) {
    while x >= 0x80 {
        out.push((x as u8) | 0x80);
        x >>= 7;
    }
    out.push(x as u8);
}

fn get_varint(b: &[u8], pos: &mut usize) -> Result<u64, String> {
    let mut x: u64 = 0;
    let mut shift = 0;
    loop {
        let byte = *b.get(*pos).ok_or("truncated varint")?;
        *pos += 1;
        if shift >= 64 {
            return Err("varint too long".into());
        }
        x |= ((byte & 0x7f) as u64) << shift;
        if byte & 0x80 == 0 {
            return Ok(x);
        }
        shift += 7;
    }
}

/// Encodes one run's samples: [u64 index][u32 count of series] then per series
/// [u64 n][n varints: deltas of the sorted keys].
pub fn encode_samples(index: u64, series: &[Vec<f64>; 4]) -> Vec<u8> {
    let total: usize = series.iter().map(Vec::len).sum();
    let mut out = Vec::with_capacity(12 + 8 * 4 + 6 * total);
    out.extend_from_slice(&index.to_le_bytes());
    out.extend_from_slice(&(series.len() as u32).to_le_bytes());
    for s in series {
        let mut keys: Vec<u64> = s.iter().map(|&x| key_of(x)).collect();
        keys.sort_unstable();
        out.extend_from_slice(&(keys.len() as u64).to_le_bytes());
        let mut prev = 0u64;
        for k in keys {
            put_varint(&mut out, k - prev);
            prev = k;
        }
    }
    out
}

/// One run's window samples: (index, APE, RPE, AD, rate error), each sorted.
pub type RunSamples = (u64, [Vec<f64>; 4]);

/// Decodes the blocks of a samples file: (index, 4 sorted series) per run.
pub fn decode_samples(bytes: &[u8]) -> Result<Vec<RunSamples>, String> {
    if bytes.len() < 8 || &bytes[..8] != SAMPLES_MAGIC {
        return Err("not a samples file of this format".into());
    }
    let mut pos = 8;
    let mut out = Vec::new();
    let take8 = |pos: &mut usize| -> Result<u64, String> {
        let b = bytes.get(*pos..*pos + 8).ok_or("truncated")?;
        *pos += 8;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
    };
    while pos < bytes.len() {
        let index = take8(&mut pos)?;
        let nser = u32::from_le_bytes(bytes.get(pos..pos + 4).ok_or("truncated")?.try_into().expect("4"));
        pos += 4;
        if nser != 4 {
            return Err(format!("run {index}: {nser} series, expected 4"));
        }
        let mut series: [Vec<f64>; 4] = Default::default();
        for s in series.iter_mut() {
            let n = take8(&mut pos)? as usize;
            if n > bytes.len() {
                return Err("corrupt series length".into());
            }
            s.reserve_exact(n);
            let mut k = 0u64;
            for _ in 0..n {
                k = k.wrapping_add(get_varint(bytes, &mut pos)?);
                s.push(value_of(k));
            }
        }
        out.push((index, series));
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// a shard

/// How to run a campaign (or a shard of it).
#[derive(Clone, Debug)]
pub struct McOptions {
    pub runs: u64,
    /// (k, K): only the runs i ≡ k (mod K).
    pub shard: (u64, u64),
    pub threads: usize,
    /// A progress bar on stderr, if it is a terminal.
    pub progress: bool,
    pub plots: bool,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ShardInfo {
    pub format: String,
    pub identity: Identity,
    pub shard: [u64; 2],
    pub indices: u64,
    pub failed: u64,
    pub threads: usize,
    pub wall_time_s: f64,
}

/// What a shard produced.
pub struct ShardResult {
    pub info: ShardInfo,
    pub records: Vec<RunRecord>,
    /// The summary of a whole campaign (K = 1).
    pub summary: Option<Summary>,
}

/// Runs the campaign's runs of one shard in parallel and writes the shard files into `out`;
/// for a whole campaign (K = 1) also the summary, report and plots.
pub fn run_campaign(p: &Prepared, opts: &McOptions, out: &Path) -> Result<ShardResult, crate::Error> {
    let (k, kk) = opts.shard;
    let indices: Vec<u64> = (0..opts.runs).filter(|i| i % kk == k).collect();
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.max(1))
        .thread_name(|i| format!("adcs-mc-{i}"))
        .build()
        .map_err(|e| crate::Error::Run(format!("cannot start the worker threads: {e}")))?;
    let progress = (opts.progress && std::io::IsTerminal::is_terminal(&std::io::stderr())).then(|| {
        let pb = ProgressBar::new(indices.len() as u64);
        pb.set_style(
            ProgressStyle::with_template("[{bar:30}] {pos}/{len} runs, {elapsed} elapsed, {eta} left {msg}")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        pb
    });
    let failed = AtomicU64::new(0);
    let wall = Instant::now();
    let results: Vec<(RunRecord, Vec<u8>)> = pool.install(|| {
        indices
            .par_iter()
            .map(|&i| {
                let (rec, samples) = run_case(p, i);
                let block = encode_samples(i, &samples);
                if let Some(pb) = &progress {
                    if !rec.ok() {
                        let n = failed.fetch_add(1, Ordering::Relaxed) + 1;
                        pb.set_message(format!("({n} failed)"));
                        let why = rec.reason.as_deref().unwrap_or("").lines().next().unwrap_or("");
                        pb.println(format!("run {i} failed: {why}"));
                    }
                    pb.inc(1);
                }
                (rec, block)
            })
            .collect()
    });
    if let Some(pb) = &progress {
        pb.finish_and_clear();
    }
    let wall_time_s = wall.elapsed().as_secs_f64();
    let records: Vec<RunRecord> = results.iter().map(|(r, _)| r.clone()).collect();
    let info = ShardInfo {
        format: SHARD_FORMAT.into(),
        identity: p.identity.clone(),
        shard: [k, kk],
        indices: indices.len() as u64,
        failed: records.iter().filter(|r| !r.ok()).count() as u64,
        threads: opts.threads,
        wall_time_s,
    };
    // the shard files
    let sp = out.join("samples.bin");
    let mut f = std::io::BufWriter::new(std::fs::File::create(&sp).map_err(|e| io_err(&sp, e))?);
    f.write_all(SAMPLES_MAGIC).map_err(|e| io_err(&sp, e))?;
    for (_, b) in &results {
        f.write_all(b).map_err(|e| io_err(&sp, e))?;
    }
    f.flush().map_err(|e| io_err(&sp, e))?;
    drop(results);
    write_records(out, &records)?;
    let sj = out.join("shard.json");
    std::fs::write(&sj, serde_json::to_string_pretty(&info).expect("plain values") + "\n")
        .map_err(|e| io_err(&sj, e))?;
    let summary = if kk == 1 { Some(summarize(&[out.to_path_buf()], out, opts.plots)?) } else { None };
    Ok(ShardResult { info, records, summary })
}

fn write_records(out: &Path, records: &[RunRecord]) -> Result<(), crate::Error> {
    let rp = out.join("runs.jsonl");
    let mut text = String::new();
    for r in records {
        text.push_str(&serde_json::to_string(r).expect("plain values"));
        text.push('\n');
    }
    std::fs::write(&rp, text).map_err(|e| io_err(&rp, e))?;
    write_csv(&out.join("campaign.csv"), records)
}

/// The figure keys of the requirements and goals, in their order (as in `metrics`).
pub const REQUIREMENT_FIGURES: [&str; 5] =
    ["detumble_time_s", "ape_p9973_deg", "rpe_p9973_deg_s", "ad_error_p9973_deg", "rw_h_max_abs_nms"];
pub const GOAL_FIGURES: [&str; 7] = [
    "detumble_time_s",
    "handover_time_s",
    "ape_p9973_deg",
    "rpe_p9973_deg_s",
    "ad_error_p9973_deg",
    "rate_error_p9973_rad_s",
    "rw_h_max_abs_nms",
];

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

/// campaign.csv: one row per run.
pub fn write_csv(path: &Path, records: &[RunRecord]) -> Result<(), crate::Error> {
    let mut w = csv::Writer::from_path(path).map_err(|e| io_err(path, e))?;
    let mut header: Vec<String> = vec!["index".into(), "status".into(), "reason".into()];
    header.extend(CaseInputs::columns().iter().map(|s| s.to_string()));
    header.extend(FIGURES.iter().map(|f| f.0.to_string()));
    header.extend(["window_start_s", "window_samples", "sim_time_s", "requirements_pass"].map(String::from));
    header.extend(REQUIREMENT_FIGURES.iter().map(|f| format!("req:{f}")));
    header.extend(GOAL_FIGURES.iter().map(|f| format!("goal:{f}")));
    w.write_record(&header).map_err(|e| io_err(path, e))?;
    let flag = |list: &[CheckRecord], f: &str| -> String {
        list.iter().find(|c| c.figure == f).map_or(String::new(), |c| if c.pass { "1".into() } else { "0".into() })
    };
    for r in records {
        let mut row = vec![
            r.index.to_string(),
            r.status.clone(),
            r.reason.as_deref().and_then(|s| s.lines().next()).unwrap_or("").to_string(),
        ];
        match &r.inputs {
            Some(i) => row.extend(i.values()),
            None => row.extend(CaseInputs::columns().iter().map(|_| String::new())),
        }
        row.extend(FIGURES.iter().map(|f| opt(r.figures.get(f.0))));
        row.push(opt(r.figures.window_start_s));
        row.push(r.figures.window_samples.to_string());
        row.push(r.sim_time_s.to_string());
        let all = r.completed && !r.requirements.is_empty() && r.requirements.iter().all(|c| c.pass);
        row.push(if all { "1".into() } else { "0".into() });
        row.extend(REQUIREMENT_FIGURES.iter().map(|f| flag(&r.requirements, f)));
        row.extend(GOAL_FIGURES.iter().map(|f| flag(&r.goals, f)));
        w.write_record(&row).map_err(|e| io_err(path, e))?;
    }
    w.flush().map_err(|e| io_err(path, e))
}

// ---------------------------------------------------------------------------------------
// the summary

/// One figure over the campaign.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FigureSummary {
    pub figure: String,
    pub unit: String,
    /// "samples": the evaluation windows' samples of all completed runs, pooled; "runs": one
    /// value per run.
    pub over: String,
    /// The 99.73th percentile (type 7) over `count` values.
    pub p9973: Option<f64>,
    pub max: Option<f64>,
    pub count: u64,
    pub runs_with_value: u64,
    pub runs_without_value: u64,
    /// The run with the largest value of its own figure; a run without a value, if any (the
    /// lowest index), since it never reached the figure.
    pub worst_run: Option<u64>,
    pub worst_run_value: Option<f64>,
    pub note: Option<String>,
}

/// A requirement or goal over the campaign.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CampaignCheck {
    pub figure: String,
    pub description: String,
    pub unit: String,
    pub bound: String,
    /// The smallest limit of the runs (the wheel's limit is dispersed with the wheel).
    pub limit: f64,
    /// The figure's 99.73th percentile over the campaign.
    pub value: Option<f64>,
    /// The value meets the limit, and at most 0.27 % of the runs have no value.
    pub pass: bool,
    pub runs_pass: u64,
    pub pass_rate: f64,
    pub runs_without_value: u64,
    pub note: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FailedRun {
    pub index: u64,
    pub reason: String,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunCounts {
    pub total: u64,
    pub ok: u64,
    pub failed: u64,
    pub completed: u64,
    pub all_requirements_pass: u64,
    pub failed_runs: Vec<FailedRun>,
}

/// summary.json.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub format: String,
    pub campaign: Identity,
    pub percentile: f64,
    pub runs: RunCounts,
    pub figures: Vec<FigureSummary>,
    pub requirements: Vec<CampaignCheck>,
    pub goals: Vec<CampaignCheck>,
}

/// The type-7 percentile of a sorted slice (as [`metrics::percentile`], without the sort).
fn percentile_sorted(x: &[f64], p: f64) -> Option<f64> {
    if x.is_empty() {
        return None;
    }
    if x.iter().any(|v| v.is_nan()) {
        return Some(f64::NAN);
    }
    let h = (x.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(x.len() - 1);
    Some(x[lo] + (h - lo as f64) * (x[hi] - x[lo]))
}

/// How many runs may lack a figure for the campaign still to meet it at 99.73 %.
pub fn allowed_missing(n: u64) -> u64 {
    ((1.0 - P_3SIGMA) * n as f64 + 1e-9).floor() as u64
}

fn meets(bound: &str, v: f64, limit: f64) -> bool {
    v.is_finite() && if bound == "<" { v < limit } else { v <= limit }
}

struct Loaded {
    shards: Vec<ShardInfo>,
    records: Vec<RunRecord>,
    /// Pooled sorted samples per pooled figure.
    pooled: [Vec<f64>; 4],
}

fn load(dirs: &[PathBuf]) -> Result<Loaded, crate::Error> {
    if dirs.is_empty() {
        return Err(crate::Error::Run("merge: no shard folder given".into()));
    }
    let mut shards = Vec::new();
    let mut by_index: BTreeMap<u64, (RunRecord, usize)> = BTreeMap::new();
    let mut pooled: [Vec<f64>; 4] = Default::default();
    let mut have_samples: BTreeMap<u64, usize> = BTreeMap::new();
    for (d, dir) in dirs.iter().enumerate() {
        let sj = dir.join("shard.json");
        let text = std::fs::read_to_string(&sj)
            .map_err(|e| crate::Error::Io(format!("{}: not a shard folder ({}: {e})", dir.display(), sj.display())))?;
        let info: ShardInfo = serde_json::from_str(&text).map_err(|e| io_err(&sj, e))?;
        if info.format != SHARD_FORMAT {
            return Err(io_err(&sj, format!("format {:?}, expected {SHARD_FORMAT:?}", info.format)));
        }
        if let Some(first) = shards.first() {
            let first: &ShardInfo = first;
            if first.identity != info.identity {
                let a = serde_json::to_value(&first.identity).expect("plain");
                let b = serde_json::to_value(&info.identity).expect("plain");
                let what: Vec<String> = a
                    .as_object()
                    .expect("object")
                    .iter()
                    .filter(|(k, v)| b.get(k.as_str()) != Some(v))
                    .map(|(k, _)| k.clone())
                    .collect();
                return Err(crate::Error::Run(format!(
                    "merge: {} and {} are shards of different campaigns (they differ in: {}); run every shard with the same campaign, --runs and FMUs",
                    dirs[0].display(),
                    dir.display(),
                    what.join(", ")
                )));
            }
        }
        let rp = dir.join("runs.jsonl");
        let f = std::fs::File::open(&rp).map_err(|e| io_err(&rp, e))?;
        for (n, line) in std::io::BufReader::new(f).lines().enumerate() {
            let line = line.map_err(|e| io_err(&rp, e))?;
            if line.trim().is_empty() {
                continue;
            }
            let r: RunRecord = serde_json::from_str(&line).map_err(|e| io_err(&rp, format!("line {}: {e}", n + 1)))?;
            if let Some((_, other)) = by_index.get(&r.index) {
                return Err(crate::Error::Run(format!(
                    "merge: run {} is in both {} and {}",
                    r.index,
                    dirs[*other].display(),
                    dir.display()
                )));
            }
            by_index.insert(r.index, (r, d));
        }
        let sp = dir.join("samples.bin");
        let bytes = std::fs::read(&sp).map_err(|e| io_err(&sp, e))?;
        for (index, series) in decode_samples(&bytes).map_err(|e| io_err(&sp, e))? {
            if have_samples.insert(index, d).is_some() {
                return Err(io_err(&sp, format!("the samples of run {index} appear twice")));
            }
            for (k, s) in series.into_iter().enumerate() {
                pooled[k].extend(s);
            }
        }
        shards.push(info);
    }
    let n = shards[0].identity.runs;
    let missing: Vec<u64> = (0..n).filter(|i| !by_index.contains_key(i)).collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(|i| i.to_string()).collect();
        return Err(crate::Error::Run(format!(
            "merge: {} of the campaign's {n} runs are in none of the shards given (runs {}{}); give every shard",
            missing.len(),
            shown.join(", "),
            if missing.len() > 10 { ", …" } else { "" }
        )));
    }
    if let Some(extra) = by_index.keys().find(|&&i| i >= n) {
        return Err(crate::Error::Run(format!("merge: run {extra} is beyond the campaign's {n} runs")));
    }
    for (i, (_, d)) in &by_index {
        if have_samples.get(i) != Some(d) {
            return Err(crate::Error::Run(format!(
                "merge: the samples of run {i} are missing from {}",
                dirs[*d].display()
            )));
        }
    }
    // f64::total_cmp is a total order (equal keys are equal bits), so the parallel sort gives
    // the same vector as any other sort: the summary stays byte-identical
    for p in pooled.iter_mut() {
        rayon::slice::ParallelSliceMut::par_sort_unstable_by(p.as_mut_slice(), f64::total_cmp);
    }
    Ok(Loaded { shards, records: by_index.into_values().map(|(r, _)| r).collect(), pooled })
}

fn figure_summary(key: &str, unit: &str, pooled: Option<&[f64]>, records: &[RunRecord]) -> FigureSummary {
    let n = records.len() as u64;
    let with: Vec<(u64, f64)> = records.iter().filter_map(|r| r.value(key).map(|v| (r.index, v))).collect();
    let without: Vec<&RunRecord> = records.iter().filter(|r| r.value(key).is_none()).collect();
    let per_run: Vec<f64>;
    let (values, over): (&[f64], &str) = match pooled {
        Some(s) => (s, "samples"),
        None => {
            let mut v: Vec<f64> = with.iter().map(|x| x.1).collect();
            v.sort_unstable_by(f64::total_cmp);
            per_run = v;
            (&per_run, "runs")
        }
    };
    let p = percentile_sorted(values, P_3SIGMA);
    let (worst_run, worst_run_value) = match without.first() {
        Some(r) => (Some(r.index), None),
        None => {
            let mut best: Option<(u64, f64)> = None;
            for &(i, v) in &with {
                if !matches!(best, Some((_, b)) if v <= b) {
                    best = Some((i, v));
                }
            }
            (best.map(|b| b.0), best.map(|b| b.1))
        }
    };
    let mut notes = Vec::new();
    if p.is_some_and(|v| v.is_nan()) {
        notes.push("NaN among the samples".to_string());
    }
    if let Some(r) = without.first() {
        let why = r.reason.as_deref().and_then(|s| s.lines().next()).map(str::to_string).unwrap_or_else(|| match key {
            k if POOLED.contains(&k) => "no sample in the evaluation window".to_string(),
            _ => "not reached within the run".to_string(),
        });
        notes.push(format!("{} of {n} runs have no value (first: run {}: {why})", without.len(), r.index));
    }
    FigureSummary {
        figure: key.into(),
        unit: unit.into(),
        over: over.into(),
        p9973: p.filter(|v| v.is_finite()),
        max: values.iter().rev().find(|v| !v.is_nan()).copied(),
        count: values.len() as u64,
        runs_with_value: with.len() as u64,
        runs_without_value: without.len() as u64,
        worst_run,
        worst_run_value,
        note: (!notes.is_empty()).then(|| notes.join("; ")),
    }
}

fn campaign_checks(records: &[RunRecord], figures: &[FigureSummary], goals: bool) -> Vec<CampaignCheck> {
    let keys: &[&str] = if goals { &GOAL_FIGURES } else { &REQUIREMENT_FIGURES };
    let n = records.len() as u64;
    let allowed = allowed_missing(n);
    keys.iter()
        .map(|&key| {
            let checks: Vec<&CheckRecord> = records
                .iter()
                .filter_map(|r| (if goals { &r.goals } else { &r.requirements }).iter().find(|c| c.figure == key))
                .collect();
            // the smallest limit, the first run's description with it
            let tightest = checks.iter().copied().reduce(|a, b| if b.limit < a.limit { b } else { a });
            let fs = figures.iter().find(|f| f.figure == key).expect("every checked figure is summarised");
            let runs_pass = records
                .iter()
                .filter(|r| {
                    r.completed
                        && (if goals { &r.goals } else { &r.requirements }).iter().any(|c| c.figure == key && c.pass)
                })
                .count() as u64;
            let (description, unit, bound, limit) = match tightest {
                Some(c) => (c.description.clone(), c.unit.clone(), c.bound.clone(), c.limit),
                None => (key.to_string(), String::new(), "<".to_string(), f64::NAN),
            };
            let value = fs.p9973;
            let mut notes = Vec::new();
            let value_ok = value.is_some_and(|v| meets(&bound, v, limit));
            if value.is_none() {
                notes.push("no value over the campaign".to_string());
            }
            if fs.runs_without_value > allowed {
                notes.push(format!(
                    "{} runs have no value, more than the {allowed} (0.27 % of {n}) a 99.73 % figure may leave out",
                    fs.runs_without_value
                ));
            }
            CampaignCheck {
                figure: key.into(),
                description,
                unit,
                bound,
                limit: if limit.is_finite() { limit } else { 0.0 },
                value,
                pass: value_ok && fs.runs_without_value <= allowed,
                runs_pass,
                pass_rate: if n > 0 { runs_pass as f64 / n as f64 } else { 0.0 },
                runs_without_value: fs.runs_without_value,
                note: (!notes.is_empty()).then(|| notes.join("; ")),
            }
        })
        .collect()
}

fn summary_of(l: &Loaded) -> Summary {
    let r = &l.records;
    let figures: Vec<FigureSummary> = FIGURES
        .iter()
        .map(|&(key, unit, is_pooled)| {
            let pooled = is_pooled.then(|| l.pooled[POOLED.iter().position(|p| *p == key).expect("pooled")].as_slice());
            figure_summary(key, unit, pooled, r)
        })
        .collect();
    let requirements = campaign_checks(r, &figures, false);
    let goals = campaign_checks(r, &figures, true);
    Summary {
        format: "adcs-montecarlo-summary/1".into(),
        campaign: l.shards[0].identity.clone(),
        percentile: 99.73,
        runs: RunCounts {
            total: r.len() as u64,
            ok: r.iter().filter(|x| x.ok()).count() as u64,
            failed: r.iter().filter(|x| !x.ok()).count() as u64,
            completed: r.iter().filter(|x| x.completed).count() as u64,
            all_requirements_pass: r
                .iter()
                .filter(|x| x.completed && !x.requirements.is_empty() && x.requirements.iter().all(|c| c.pass))
                .count() as u64,
            failed_runs: r
                .iter()
                .filter(|x| !x.ok())
                .map(|x| FailedRun {
                    index: x.index,
                    reason: x.reason.as_deref().and_then(|s| s.lines().next()).unwrap_or("").to_string(),
                })
                .collect(),
        },
        figures,
        requirements,
        goals,
    }
}

/// Reads shard folders (one, for a one-process campaign) and writes the campaign's
/// `summary.json`, `campaign.csv`, `runs.jsonl`, `report.md` and plots into `out`.
pub fn summarize(dirs: &[PathBuf], out: &Path, plots: bool) -> Result<Summary, crate::Error> {
    let l = load(dirs)?;
    let s = summary_of(&l);
    std::fs::create_dir_all(out).map_err(|e| io_err(out, e))?;
    let sj = out.join("summary.json");
    std::fs::write(&sj, serde_json::to_string_pretty(&s).expect("plain values") + "\n").map_err(|e| io_err(&sj, e))?;
    write_records(out, &l.records)?;
    let plot_files = if plots { campaign_plots(&out.join("plots"), &s, &l)? } else { Vec::new() };
    let md = out.join("report.md");
    std::fs::write(&md, report_md(&s, &l, dirs, &plot_files)).map_err(|e| io_err(&md, e))?;
    Ok(s)
}

// ---------------------------------------------------------------------------------------
// plots and report

fn limits_of<'a>(s: &'a Summary, key: &str) -> (Option<&'a CampaignCheck>, Option<&'a CampaignCheck>) {
    (s.requirements.iter().find(|c| c.figure == key), s.goals.iter().find(|c| c.figure == key))
}

/// At most `m` points of the empirical CDF of sorted `x`, denser in the top 1 %.
fn ecdf_points(x: &[f64], m: usize) -> Vec<(f64, f64)> {
    let n = x.len();
    if n == 0 {
        return vec![];
    }
    let mut ranks: Vec<usize> = if n <= m {
        (0..n).collect()
    } else {
        let a = (0..m / 2).map(|j| j * (n - 1) / (m / 2 - 1));
        let top = n - n.div_ceil(100);
        let b = (0..m / 2).map(|j| top + j * (n - 1 - top) / (m / 2 - 1).max(1));
        a.chain(b).collect()
    };
    ranks.sort_unstable();
    ranks.dedup();
    // as steps: F jumps at each value
    let mut pts = Vec::with_capacity(2 * ranks.len());
    let mut prev = 0.0;
    for &k in &ranks {
        let f = (k + 1) as f64 / n as f64;
        pts.push((x[k], prev));
        pts.push((x[k], f));
        prev = f;
    }
    pts
}

/// The histogram of sorted finite `x` as a step outline, fraction per bin (edges by binary
/// search: no pass over every sample).
fn histogram(x: &[f64], axis: &Axis, bins: usize) -> Vec<(f64, f64)> {
    let edge = |k: usize| {
        let f = k as f64 / bins as f64;
        if axis.log {
            (axis.min.ln() + f * (axis.max.ln() - axis.min.ln())).exp()
        } else {
            axis.min + f * (axis.max - axis.min)
        }
    };
    let n = x.len().max(1) as f64;
    let below = |e: f64| x.partition_point(|v| *v < e);
    let mut pts = vec![(edge(0), 0.0)];
    for k in 0..bins {
        // the first bin takes what lies below the axis, the last what lies above
        let lo = if k == 0 { 0 } else { below(edge(k)) };
        let hi = if k + 1 == bins { x.len() } else { below(edge(k + 1)) };
        let y = (hi - lo) as f64 / n;
        pts.push((edge(k), y));
        pts.push((edge(k + 1), y));
    }
    pts.push((edge(bins), 0.0));
    pts
}

fn campaign_plots(dir: &Path, s: &Summary, l: &Loaded) -> Result<Vec<PathBuf>, crate::Error> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let mut files = Vec::new();
    for (fi, &(key, unit, is_pooled)) in FIGURES.iter().enumerate() {
        let per_run: Vec<f64>;
        let all: &[f64] = if is_pooled {
            &l.pooled[POOLED.iter().position(|p| *p == key).expect("pooled")]
        } else {
            let mut v: Vec<f64> = l.records.iter().filter_map(|r| r.value(key)).collect();
            v.sort_unstable_by(f64::total_cmp);
            per_run = v;
            &per_run
        };
        // sorted by the total order: the finite values are one run in the middle
        let values = &all[all.partition_point(|v| !v.is_finite() && v.is_sign_negative())..];
        let values = &values[..values.partition_point(|v| v.is_finite())];
        let fs = &s.figures[fi];
        let (req, goal) = limits_of(s, key);
        let mut refs: Vec<f64> = Vec::new();
        refs.extend(values.first());
        refs.extend(values.last());
        refs.extend(req.map(|c| c.limit));
        refs.extend(goal.map(|c| c.limit));
        let log = is_pooled;
        let x = if log {
            if let Some(v) = values.get(values.partition_point(|v| *v <= 0.0)) {
                refs.push(*v);
            }
            let (lo, hi) = refs
                .iter()
                .filter(|v| **v > 0.0 && v.is_finite())
                .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
            if lo.is_finite() {
                Axis::log(10f64.powf(lo.log10().floor()), 10f64.powf(hi.log10().ceil()))
            } else {
                Axis::log(1e-6, 1.0)
            }
        } else {
            Axis::lin_fit(refs.iter())
        };
        let what = if is_pooled { "samples of all runs' evaluation windows" } else { "runs" };
        let mut vl: Vec<(f64, String, plotters::style::RGBColor)> = Vec::new();
        if let Some(c) = req {
            vl.push((c.limit, format!("requirement {} {}", num(c.limit), unit), RED));
        }
        if let Some(c) = goal {
            vl.push((c.limit, format!("goal {} {}", num(c.limit), unit), COLORS[2]));
        }
        if let Some(p) = fs.p9973 {
            vl.push((p, format!("99.73 % = {} {}", num(p), unit), GREY));
        }
        let hist = histogram(values, &x, 40);
        let ymax = hist.iter().map(|p| p.1).fold(0.0, f64::max).max(1e-9);
        let mut ph = Panel::new(
            &format!("{key}: histogram ({} {what})", values.len()),
            &format!("{key} [{unit}]"),
            "fraction",
            x,
            Axis::lin(0.0, 1.05 * ymax),
        );
        ph.series.push(Series { label: String::new(), points: hist, color: COLORS[0] });
        ph.vlines = vl.clone();
        let mut pc =
            Panel::new(&format!("{key}: empirical CDF"), &format!("{key} [{unit}]"), "F", x, Axis::lin(0.0, 1.3));
        pc.series.push(Series { label: String::new(), points: ecdf_points(values, 4000), color: COLORS[0] });
        pc.hlines.push((P_3SIGMA, "0.9973".into(), GREY));
        pc.vlines = vl;
        let p = dir.join(format!("{key}.svg"));
        files.push(plots::svg(&p, (1300, 480), 1, 2, &[ph, pc]).map_err(crate::Error::Io)?);
    }
    Ok(files)
}

fn val(x: Option<f64>, unit: &str) -> String {
    x.map_or("—".into(), |v| format!("{} {unit}", num(v)).trim_end().to_string())
}

fn check_row(c: Option<&CampaignCheck>, n: u64) -> (String, String, String) {
    match c {
        None => ("—".into(), "".into(), "".into()),
        Some(c) => (
            format!("{} {} {}", if c.bound == "<" { "<" } else { "≤" }, num(c.limit), c.unit),
            if c.pass { "**pass**".into() } else { "**FAIL**".into() },
            format!("{} / {n} ({} %)", c.runs_pass, num(100.0 * c.pass_rate)),
        ),
    }
}

/// One row of the report's settling-time table: what a settling time S would give, from each
/// run's handover, APE-settled and end times alone (no re-run).
#[derive(Clone, Debug, PartialEq)]
struct SettlingRow {
    settling_s: f64,
    /// Runs without a window sample: failed or incomplete, no handover, or handover + S at or
    /// after the run's end.
    runs_without_window: u64,
    /// Runs with a window whose APE is not yet below 5° for good at its start.
    runs_still_acquiring: u64,
    /// Share of the pooled window time before each run's APE stays below 5° (an upper bound on
    /// the share of APE samples above 5°).
    unsettled_share: f64,
}

/// The table for the settling times `ss` [s]. A run's APE is below 5° for good from its
/// `ape_settled_time_s` (never, when absent), so a share ≤ 0.27 % bounds the pooled APE
/// 99.73th percentile below 5° by construction.
fn settling_rows(records: &[RunRecord], ss: &[f64]) -> Vec<SettlingRow> {
    ss.iter()
        .map(|&settling_s| {
            let (mut without, mut acquiring, mut bad, mut total) = (0u64, 0u64, 0.0f64, 0.0f64);
            for r in records {
                let f = &r.figures;
                let start = f.handover_time_s.map(|h| h + settling_s);
                match start {
                    Some(t0) if r.ok() && r.completed && t0 < r.sim_time_s => {
                        let settled = f.ape_settled_time_s.unwrap_or(f64::INFINITY);
                        if settled > t0 {
                            acquiring += 1;
                        }
                        total += r.sim_time_s - t0;
                        bad += (settled.min(r.sim_time_s) - t0).max(0.0);
                    }
                    _ => without += 1,
                }
            }
            SettlingRow {
                settling_s,
                runs_without_window: without,
                runs_still_acquiring: acquiring,
                unsettled_share: if total > 0.0 { bad / total } else { f64::NAN },
            }
        })
        .collect()
}

fn report_md(s: &Summary, l: &Loaded, dirs: &[PathBuf], plots: &[PathBuf]) -> String {
    let mut o = String::new();
    let c = &s.campaign;
    let n = s.runs.total;
    let _ = writeln!(o, "# Monte Carlo campaign `{}`\n", c.name);
    if !c.description.is_empty() {
        let _ = writeln!(o, "{}\n", c.description);
    }
    let _ = writeln!(
        o,
        "{n} runs, campaign seed {}, stop time {} s, evaluation window from handover + {} s (settling) to the end of each run. \
         Inputs (campaign, scenario, system) FNV-1a {}; FMUs: {}.\n",
        c.seed,
        num(c.stop_time_s),
        num(c.settling_time_s),
        c.inputs_fnv1a64,
        c.fmus.iter().map(|f| format!("`{}` {} ({})", f.component, f.file, f.fnv1a64)).collect::<Vec<_>>().join(", ")
    );
    let _ = writeln!(
        o,
        "Runs: **{} ok**, **{} failed**, {} ran to the stop time, {} met every seed requirement.\n",
        s.runs.ok, s.runs.failed, s.runs.completed, s.runs.all_requirements_pass
    );

    let _ = writeln!(o, "## Seed requirements at 99.73 % over the campaign, with the goals beside them\n");
    let _ = writeln!(
        o,
        "The value is the 99.73th percentile of the figure over the campaign: over the pooled samples of every \
         completed run's evaluation window for APE, RPE and the determination and rate errors, over the runs for \
         the others. A requirement is met when that value meets the limit and at most {} run(s) (0.27 % of {n}) \
         have no value (failed, or no sample in the window). `runs` counts the runs that meet it on their own.\n",
        allowed_missing(n)
    );
    let _ = writeln!(o, "| figure | campaign 3σ | seed requirement | met | runs | goal | met | runs | worst run |");
    let _ = writeln!(o, "| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for key in GOAL_FIGURES {
        let f = s.figures.iter().find(|f| f.figure == key).expect("figure");
        let (req, goal) = limits_of(s, key);
        let (rl, rp, rr) = check_row(req, n);
        let (gl, gp, gr) = check_row(goal, n);
        let worst = match (f.worst_run, f.worst_run_value) {
            (Some(i), Some(v)) => format!("{i} ({} {})", num(v), f.unit),
            (Some(i), None) => format!("{i} (no value)"),
            _ => "—".into(),
        };
        let _ =
            writeln!(o, "| `{key}` | {} | {rl} | {rp} | {rr} | {gl} | {gp} | {gr} | {worst} |", val(f.p9973, &f.unit));
    }
    for ch in s.requirements.iter().chain(&s.goals) {
        if let Some(note) = &ch.note {
            let _ = writeln!(o, "\n- `{}` ({}): {note}", ch.figure, ch.description);
        }
    }

    let _ = writeln!(o, "\n## Figures over the campaign\n");
    let _ = writeln!(o, "| figure | over | values | 99.73 % | max | runs without value | worst run | note |");
    let _ = writeln!(o, "| --- | --- | --- | --- | --- | --- | --- | --- |");
    for f in &s.figures {
        let _ = writeln!(
            o,
            "| `{}` | {} | {} | {} | {} | {} | {} | {} |",
            f.figure,
            f.over,
            f.count,
            val(f.p9973, &f.unit),
            val(f.max, &f.unit),
            f.runs_without_value,
            f.worst_run.map_or("—".into(), |i| i.to_string()),
            f.note.as_deref().unwrap_or("")
        );
    }

    let _ = writeln!(o, "\n## Other settling times (for whoever owns the requirement, not a choice)\n");
    let _ = writeln!(
        o,
        "The figures above use the scenario's settling time, {} s after the handover. What other values would \
         give, from each run's handover, `ape_settled_time_s` (the APE below 5° for good from then) and end alone: \
         the runs without a window sample (at most {} may lack a value), the runs still acquiring at the window's \
         start, and the share of the pooled window time before the APE has settled, which bounds the share of APE \
         samples above 5° (≤ 0.27 % guarantees a pooled APE 3σ below 5°; RPE and the estimation errors are not \
         bounded by it).\n",
        num(c.settling_time_s),
        allowed_missing(n)
    );
    let mut ss: Vec<f64> = [3000.0, 4000.0, 5000.0, 5500.0, 6000.0, 6500.0, 7000.0, c.settling_time_s].to_vec();
    ss.sort_by(f64::total_cmp);
    ss.dedup();
    let _ = writeln!(
        o,
        "| settling time | runs without window | runs still acquiring | window time before the APE settles |"
    );
    let _ = writeln!(o, "| --- | --- | --- | --- |");
    for row in settling_rows(&l.records, &ss) {
        let mark = if row.settling_s == c.settling_time_s { " (this campaign)" } else { "" };
        let _ = writeln!(
            o,
            "| {} s{mark} | {} | {} | {} |",
            num(row.settling_s),
            row.runs_without_window,
            row.runs_still_acquiring,
            if row.unsettled_share.is_finite() {
                format!("{:.3} %", 100.0 * row.unsettled_share)
            } else {
                "—".into()
            }
        );
    }

    let _ = writeln!(o, "\n## Dispersions\n");
    let _ = writeln!(o, "| quantity | distribution |\n| --- | --- |");
    if let Some(m) = c.dispersions.as_object() {
        for (k, v) in m {
            let _ = writeln!(o, "| `{k}` | `{}` |", serde_json::to_string(v).unwrap_or_default());
        }
    }
    let _ = writeln!(
        o,
        "\n`gnc = \"nominal\"`: the GNC keeps its nominal (onboard, datasheet) value while the plant's is dispersed; \
         `\"true\"`: the GNC is told the dispersed value. Run i draws every quantity from its own ChaCha20 stream \
         keyed by (campaign seed, quantity) with stream number i, so it is the same whatever the order, threads, \
         shards or machine. Replay it with its full results and plots: `adcs run --case i --campaign FILE`."
    );

    if !s.runs.failed_runs.is_empty() {
        let _ = writeln!(o, "\n## Failed runs\n");
        let _ = writeln!(o, "| run | reason |\n| --- | --- |");
        for f in s.runs.failed_runs.iter().take(100) {
            let _ = writeln!(o, "| {} | {} |", f.index, f.reason.replace('|', "\\|"));
        }
        if s.runs.failed_runs.len() > 100 {
            let _ = writeln!(o, "\n… and {} more (campaign.csv has them all).", s.runs.failed_runs.len() - 100);
        }
    }

    let _ = writeln!(o, "\n## Where the runs ran\n");
    let _ = writeln!(o, "| shard | runs | failed | threads | wall time |\n| --- | --- | --- | --- | --- |");
    let mut total = 0.0;
    for (sh, d) in l.shards.iter().zip(dirs) {
        total += sh.wall_time_s;
        let _ = writeln!(
            o,
            "| {}/{} (`{}`) | {} | {} | {} | {} s |",
            sh.shard[0],
            sh.shard[1],
            d.display(),
            sh.indices,
            sh.failed,
            sh.threads,
            num(sh.wall_time_s)
        );
    }
    if n > 0 && total > 0.0 {
        let _ = writeln!(
            o,
            "\nSum of the shards' wall times: {} s, {} s per run (this section is the only one that depends on where and how the runs ran; summary.json does not).",
            num(total),
            num(total / n as f64)
        );
    }
    let _ = writeln!(
        o,
        "\n## Definitions\n\n- A run **failed** when a unit stopped it (FMU error, refused parameter), when it has no mission \
         figures, or when the true ‖ω‖ never fell to the detumbling threshold within the run; the campaign goes on.\n\
         - Percentiles are type 7 (linear between closest ranks, numpy's default), as for one run.\n\
         - The per-sample figures pool every sample of the evaluation windows of all completed runs, exactly: \
         the shards keep every such sample (samples.bin), and the merge computes the same summary.json as one machine.\n\
         - Worst run: the run with the largest value of its own figure, or the first run without a value.\n"
    );
    if !plots.is_empty() {
        let _ = writeln!(o, "## Plots\n");
        for p in plots {
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let _ = writeln!(o, "![{name}](plots/{name})\n");
        }
    }
    o
}

/// The requirement table of a summary for the terminal.
pub fn summary_text(s: &Summary) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "campaign `{}`: {} runs, {} ok, {} failed",
        s.campaign.name, s.runs.total, s.runs.ok, s.runs.failed
    );
    for (title, list) in [("Seed requirements at 99.73 % over the campaign:", &s.requirements), ("Goals:", &s.goals)] {
        let _ = writeln!(o, "{title}");
        let w = list.iter().map(|c| c.description.chars().count()).max().unwrap_or(10);
        for c in list {
            let pad = w.saturating_sub(c.description.chars().count());
            let _ = writeln!(
                o,
                "  {}{}  {:<22} {} {:<18} {}  ({} % of runs){}",
                c.description,
                " ".repeat(pad),
                val(c.value, &c.unit),
                if c.bound == "<" { "<" } else { "≤" },
                format!("{} {}", num(c.limit), c.unit),
                if c.pass { "pass" } else { "FAIL" },
                num(100.0 * c.pass_rate),
                c.note.as_ref().map_or(String::new(), |n| format!("  ({n})"))
            );
        }
    }
    o
}

/// Parses `k/K` of `--shard`.
pub fn parse_shard(s: &str) -> Result<(u64, u64), String> {
    let (a, b) = s.split_once('/').ok_or_else(|| format!("--shard {s:?}: expected k/K, e.g. 0/3"))?;
    let k: u64 = a.trim().parse().map_err(|_| format!("--shard {s:?}: k is not a whole number"))?;
    let kk: u64 = b.trim().parse().map_err(|_| format!("--shard {s:?}: K is not a whole number"))?;
    if kk == 0 || k >= kk {
        return Err(format!("--shard {s:?}: expected 0 ≤ k < K (shard k runs the runs i ≡ k mod K)"));
    }
    Ok((k, kk))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: the settling-time table by hand on three runs ending at 10 000 s — A hands over at
    /// 1000 s and settles at 4000 s, B hands over at 5000 s and never settles, C failed. S = 2000:
    /// windows A [3000, 10000] (1000 s unsettled), B [7000, 10000] (all 3000 s) → 1 without
    /// (C), 2 acquiring, share 4000/10000; S = 5000: A [6000, 10000] settled, B none → 2 without,
    /// 0 acquiring, share 0.
    #[test]
    fn settling_rows_by_hand() {
        let run = |index, status: &str, handover: Option<f64>, settled: Option<f64>| RunRecord {
            index,
            status: status.into(),
            reason: None,
            completed: status == "ok",
            sim_time_s: 10_000.0,
            inputs: None,
            figures: RunFigures { handover_time_s: handover, ape_settled_time_s: settled, ..Default::default() },
            requirements: vec![],
            goals: vec![],
        };
        let recs =
            [run(0, "ok", Some(1000.0), Some(4000.0)), run(1, "ok", Some(5000.0), None), run(2, "failed", None, None)];
        let rows = settling_rows(&recs, &[2000.0, 5000.0]);
        assert_eq!((rows[0].runs_without_window, rows[0].runs_still_acquiring), (1, 2));
        assert!((rows[0].unsettled_share - 0.4).abs() < 1e-15);
        assert_eq!((rows[1].runs_without_window, rows[1].runs_still_acquiring), (2, 0));
        assert_eq!(rows[1].unsettled_share, 0.0);
    }

    /// Truth: the encoding is lossless for any f64, including signs, zeros, subnormals,
    /// infinities and NaN, and sorts by the total order.
    #[test]
    fn samples_roundtrip() {
        let a = vec![3.5, 0.0, -0.0, 1e-310, f64::INFINITY, 2.0e-5, f64::NAN, -1.0, 7.25e3, 2.0e-5];
        let b: Vec<f64> = (0..10_000).map(|k| ((k * 7919) % 10_007) as f64 * 1.234e-4 + 1e-9).collect();
        let series = [a.clone(), b.clone(), vec![], vec![42.0]];
        let mut bytes = SAMPLES_MAGIC.to_vec();
        bytes.extend(encode_samples(17, &series));
        bytes.extend(encode_samples(3, &[vec![1.0], vec![], vec![], vec![]]));
        let d = decode_samples(&bytes).unwrap();
        assert_eq!(d.len(), 2);
        assert_eq!(d[0].0, 17);
        for (got, want) in d[0].1.iter().zip(&series) {
            let mut w = want.clone();
            w.sort_by(f64::total_cmp);
            assert_eq!(got.len(), w.len());
            for (x, y) in got.iter().zip(&w) {
                assert_eq!(x.to_bits(), y.to_bits());
            }
        }
        assert_eq!(d[1].1[0], vec![1.0]);
        assert!(decode_samples(&bytes[..bytes.len() - 1]).is_err());
        assert!(decode_samples(b"garbage!").is_err());
    }

    /// Truth: the percentile of a sorted slice equals `metrics::percentile`.
    #[test]
    fn sorted_percentile_equals_the_runs() {
        use crate::metrics::percentile;
        let x: Vec<f64> = (0..12345).map(|k| ((k * 31337) % 9973) as f64 * 0.37).collect();
        let mut s = x.clone();
        s.sort_by(f64::total_cmp);
        assert_eq!(percentile_sorted(&s, P_3SIGMA), percentile(&x, P_3SIGMA));
        assert_eq!(percentile_sorted(&[], P_3SIGMA), None);
        assert_eq!(allowed_missing(1000), 2);
        assert_eq!(allowed_missing(6), 0);
        assert_eq!(allowed_missing(371), 1);
    }

    #[test]
    fn shards() {
        assert_eq!(parse_shard("0/3").unwrap(), (0, 3));
        assert_eq!(parse_shard("2/3").unwrap(), (2, 3));
        assert!(parse_shard("3/3").is_err());
        assert!(parse_shard("1").is_err());
        assert!(parse_shard("0/0").is_err());
    }

    /// Truth: the requirement and goal figure lists are those of `metrics`.
    #[test]
    fn check_lists_match_the_metrics() {
        let f = metrics::Figures {
            start_time_s: 0.0,
            detumble_time_s: None,
            handover_time_s: None,
            ape_p9973_deg: None,
            rpe_p9973_deg_s: None,
            ad_error_p9973_deg: None,
            rate_error_p9973_rad_s: None,
            ape_max_deg: None,
            rpe_max_deg_s: None,
            ad_error_max_deg: None,
            rate_error_max_rad_s: None,
            rw_h_max_abs_nms: None,
            mtq_saturated_fraction: None,
            window_start_s: None,
            window_samples: 0,
            window_pointing_fraction: None,
            window_note: None,
            ape_settled_time_s: None,
        };
        let s = metrics::MetricSettings {
            settling_time_s: 1.0,
            detumble_rate_rad_s: 0.05,
            handover_rate_rad_s: 5e-3,
            pointing_mode: 2,
            orbit_period_s: 1.0,
            mtq_max_am2: 1.0,
            rw_h_limit_nms: 1.0,
        };
        let r: Vec<&str> = metrics::requirements(&f, &s).iter().map(|c| c.figure).collect();
        let g: Vec<&str> = metrics::goals(&f, &s).iter().map(|c| c.figure).collect();
        assert_eq!(r, REQUIREMENT_FIGURES);
        assert_eq!(g, GOAL_FIGURES);
        for k in r.iter().chain(&g) {
            assert!(FIGURES.iter().any(|f| f.0 == *k));
        }
    }
}
