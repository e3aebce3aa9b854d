//! The files of a shard: its identity (`shard.json`), its records (`runs.jsonl`,
//! `campaign.csv`) and its window samples (`samples.bin`, lossless), and reading them back.

use super::record::{CheckRecord, RunRecord};
use crate::campaign::{Campaign, CaseInputs};
use crate::figures::{limits, Figure, Kind, Pooling};
use crate::mission::MissionPlan;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::BufRead;
use std::path::{Path, PathBuf};

/// An error of a campaign file, with its path.
pub(super) fn io_err(p: &Path, e: impl std::fmt::Display) -> crate::Error {
    crate::Error::Io(format!("{}: {e}", p.display()))
}

/// The version of the shard files (shard.json, runs.jsonl, samples.bin).
pub const SHARD_FORMAT: &str = "adcs-montecarlo-shard/1";
pub(super) const SAMPLES_MAGIC: &[u8; 8] = b"ADCSMC1\n";
// ---------------------------------------------------------------------------------------
// identity

pub(super) fn fnv1a64(parts: &[&[u8]]) -> u64 {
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
pub(super) fn key_of(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | (1 << 63)
    }
}

pub(super) fn value_of(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

pub(super) fn put_varint(out: &mut Vec<u8>, mut x: u64) {
    while x >= 0x80 {
        out.push((x as u8) | 0x80);
        x >>= 7;
    }
    out.push(x as u8);
}

pub(super) fn get_varint(b: &[u8], pos: &mut usize) -> Result<u64, String> {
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

pub(super) fn write_records(out: &Path, records: &[RunRecord]) -> Result<(), crate::Error> {
    let rp = out.join("runs.jsonl");
    let mut text = String::new();
    for r in records {
        text.push_str(&serde_json::to_string(r).expect("plain values"));
        text.push('\n');
    }
    std::fs::write(&rp, text).map_err(|e| io_err(&rp, e))?;
    write_csv(&out.join("campaign.csv"), records)
}

pub(super) fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

/// campaign.csv: one row per run.
pub fn write_csv(path: &Path, records: &[RunRecord]) -> Result<(), crate::Error> {
    let mut w = csv::Writer::from_path(path).map_err(|e| io_err(path, e))?;
    let mut header: Vec<String> = vec!["index".into(), "status".into(), "reason".into()];
    header.extend(CaseInputs::columns().iter().map(|s| s.to_string()));
    header.extend(Figure::ALL.iter().map(|f| f.key().to_string()));
    header.extend(["window_start_s", "window_samples", "sim_time_s", "requirements_pass"].map(String::from));
    header.extend(limits(Kind::Requirement).iter().map(|l| format!("req:{}", l.figure.key())));
    header.extend(limits(Kind::Goal).iter().map(|l| format!("goal:{}", l.figure.key())));
    w.write_record(&header).map_err(|e| io_err(path, e))?;
    let flag = |list: &[CheckRecord], f: Figure| -> String {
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
        row.extend(Figure::ALL.iter().map(|&f| opt(r.figures.get(f))));
        row.push(opt(r.figures.window_start_s));
        row.push(r.figures.window_samples.to_string());
        row.push(r.sim_time_s.to_string());
        let all = r.completed && !r.requirements.is_empty() && r.requirements.iter().all(|c| c.pass);
        row.push(if all { "1".into() } else { "0".into() });
        row.extend(limits(Kind::Requirement).iter().map(|l| flag(&r.requirements, l.figure)));
        row.extend(limits(Kind::Goal).iter().map(|l| flag(&r.goals, l.figure)));
        w.write_record(&row).map_err(|e| io_err(path, e))?;
    }
    w.flush().map_err(|e| io_err(path, e))
}

pub(super) struct Loaded {
    pub(super) shards: Vec<ShardInfo>,
    pub(super) records: Vec<RunRecord>,
    /// Pooled sorted samples per pooled figure, in the order of [`Figure::POOLED`].
    pub(super) pooled: [Vec<f64>; 4],
}

impl Loaded {
    /// The pooled sorted samples of a figure that has them.
    pub(super) fn pooled_of(&self, f: Figure) -> Option<&[f64]> {
        match f.pooling() {
            Pooling::Samples(k) => Some(&self.pooled[k]),
            Pooling::Runs => None,
        }
    }
}

/// Reads the shard folders back: their identities (one campaign), records (each run once)
/// and samples (each run's with its record), and checks that every run of the campaign is there.
pub(super) fn load(dirs: &[PathBuf]) -> Result<Loaded, crate::Error> {
    if dirs.is_empty() {
        return Err(crate::Error::Run("merge: no shard folder given".into()));
    }
    let mut shards: Vec<ShardInfo> = Vec::new();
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
            check_same_campaign(first, &info, &dirs[0], dir)?;
        }
        read_runs(dirs, d, &mut by_index)?;
        read_samples(dir, d, &mut pooled, &mut have_samples)?;
        shards.push(info);
    }
    check_complete(dirs, shards[0].identity.runs, &by_index, &have_samples)?;
    // f64::total_cmp is a total order (equal keys are equal bits), so the parallel sort gives
    // the same vector as any other sort: the summary stays byte-identical
    for p in pooled.iter_mut() {
        rayon::slice::ParallelSliceMut::par_sort_unstable_by(p.as_mut_slice(), f64::total_cmp);
    }
    Ok(Loaded { shards, records: by_index.into_values().map(|(r, _)| r).collect(), pooled })
}

/// Shards merge only when their identities are equal; the message names what differs.
fn check_same_campaign(first: &ShardInfo, info: &ShardInfo, first_dir: &Path, dir: &Path) -> Result<(), crate::Error> {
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
                first_dir.display(),
                dir.display(),
                what.join(", ")
            )));
    }
    Ok(())
}

/// The records of shard `d` (`runs.jsonl`), each run in one shard only.
fn read_runs(dirs: &[PathBuf], d: usize, by_index: &mut BTreeMap<u64, (RunRecord, usize)>) -> Result<(), crate::Error> {
    let dir = &dirs[d];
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
    Ok(())
}

/// The samples of shard `d` (`samples.bin`), appended to the pooled series.
fn read_samples(
    dir: &Path,
    d: usize,
    pooled: &mut [Vec<f64>; 4],
    have_samples: &mut BTreeMap<u64, usize>,
) -> Result<(), crate::Error> {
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
    Ok(())
}

/// Every run of the campaign has its record, none beyond it, and its samples from the same shard.
fn check_complete(
    dirs: &[PathBuf],
    n: u64,
    by_index: &BTreeMap<u64, (RunRecord, usize)>,
    have_samples: &BTreeMap<u64, usize>,
) -> Result<(), crate::Error> {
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
    for (i, (_, d)) in by_index {
        if have_samples.get(i) != Some(d) {
            return Err(crate::Error::Run(format!(
                "merge: the samples of run {i} are missing from {}",
                dirs[*d].display()
            )));
        }
    }
    Ok(())
}
