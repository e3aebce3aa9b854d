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

mod record;
mod report;
mod shard;
mod summary;

pub use record::{record_of, CheckRecord, RunFigures, RunRecord};
pub use report::summary_text;
pub use shard::{decode_samples, encode_samples, write_csv, FmuIdentity, Identity, ShardInfo, SHARD_FORMAT};
pub use summary::{allowed_missing, CampaignCheck, FailedRun, FigureSummary, RunCounts, Summary};

use crate::campaign::{Campaign, CaseInputs, Nominal};
use crate::mission::{self, MissionPlan, RunOptions};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use report::{campaign_plots, report_md};
use shard::{io_err, load, write_records, SAMPLES_MAGIC};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;
use summary::summary_of;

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
    use super::shard::SAMPLES_MAGIC;
    use super::*;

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
        use crate::metrics::{percentile, P_3SIGMA};
        use adcs_core::stats::percentile_sorted;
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

    /// Truth: a run's requirements and goals are the figures' table's, in its order, with the
    /// campaign.csv columns made from the same table (and the runs.jsonl keys of the figures).
    #[test]
    fn check_lists_match_the_metrics() {
        use crate::figures::{limits, Figure, Kind};
        use crate::metrics;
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
            tracker_status_fraction: None,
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
        let r: Vec<Figure> = crate::figures::requirements(&f, &s).iter().map(|c| c.figure).collect();
        let g: Vec<Figure> = crate::figures::goals(&f, &s).iter().map(|c| c.figure).collect();
        assert_eq!(r, limits(Kind::Requirement).iter().map(|l| l.figure).collect::<Vec<_>>());
        assert_eq!(g, limits(Kind::Goal).iter().map(|l| l.figure).collect::<Vec<_>>());
        assert_eq!(
            r.iter().map(|f| f.key()).collect::<Vec<_>>(),
            ["detumble_time_s", "ape_p9973_deg", "rpe_p9973_deg_s", "ad_error_p9973_deg", "rw_h_max_abs_nms"]
        );
        let json = serde_json::to_value(RunFigures::default()).unwrap();
        let keys: Vec<&String> = json.as_object().unwrap().keys().collect();
        assert_eq!(keys.len(), Figure::ALL.len() + 2);
        for fig in Figure::ALL {
            assert!(json.get(fig.key()).is_some(), "{fig}");
        }
        let back: RunFigures = serde_json::from_value(json).unwrap();
        assert_eq!(back, RunFigures::default());
    }
}
