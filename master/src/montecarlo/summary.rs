//! The summary of a campaign (`summary.json`) from its shards' records and pooled samples.

use super::record::{CheckRecord, RunRecord};
use super::shard::{Identity, Loaded};
use crate::figures::{limits, Figure, Kind, Pooling};
use crate::metrics::P_3SIGMA;
use adcs_core::stats::percentile_sorted;
use serde::Serialize;

// ---------------------------------------------------------------------------------------
// the summary

/// One figure over the campaign.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FigureSummary {
    pub figure: Figure,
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
    /// The check as a run's, over the campaign: the smallest limit of the runs (the wheel's
    /// limit is dispersed with the wheel); the value is the figure's 99.73th percentile over
    /// the campaign; it passes when the value meets the limit and at most 0.27 % of the runs
    /// have no value.
    #[serde(flatten)]
    pub check: CheckRecord,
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

/// How many runs may lack a figure for the campaign still to meet it at 99.73 %.
pub fn allowed_missing(n: u64) -> u64 {
    ((1.0 - P_3SIGMA) * n as f64 + 1e-9).floor() as u64
}

/// One figure over the campaign: over the pooled samples (sorted) where it has them, else
/// over the runs' values.
pub(super) fn figure_summary(figure: Figure, pooled: Option<&[f64]>, records: &[RunRecord]) -> FigureSummary {
    let n = records.len() as u64;
    let with: Vec<(u64, f64)> = records.iter().filter_map(|r| r.value(figure).map(|v| (r.index, v))).collect();
    let without: Vec<&RunRecord> = records.iter().filter(|r| r.value(figure).is_none()).collect();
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
        let why =
            r.reason.as_deref().and_then(|s| s.lines().next()).map(str::to_string).unwrap_or_else(|| {
                match figure.pooling() {
                    Pooling::Samples(_) => "no sample in the evaluation window".to_string(),
                    Pooling::Runs => "not reached within the run".to_string(),
                }
            });
        notes.push(format!("{} of {n} runs have no value (first: run {}: {why})", without.len(), r.index));
    }
    FigureSummary {
        figure,
        unit: figure.unit().into(),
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

/// The requirements or goals over the campaign; `figures` is in the order of [`Figure::ALL`].
pub(super) fn campaign_checks(records: &[RunRecord], figures: &[FigureSummary], kind: Kind) -> Vec<CampaignCheck> {
    let n = records.len() as u64;
    let allowed = allowed_missing(n);
    fn of_run(r: &RunRecord, kind: Kind) -> &[CheckRecord] {
        match kind {
            Kind::Requirement => &r.requirements,
            Kind::Goal => &r.goals,
        }
    }
    limits(kind)
        .iter()
        .map(|l| {
            let key = l.figure;
            let checks: Vec<&CheckRecord> =
                records.iter().filter_map(|r| of_run(r, kind).iter().find(|c| c.figure == key)).collect();
            // the smallest limit, the first run's description with it
            let tightest = checks.iter().copied().reduce(|a, b| if b.limit < a.limit { b } else { a });
            let fs = &figures[key.index()];
            let runs_pass = records
                .iter()
                .filter(|r| r.completed && of_run(r, kind).iter().any(|c| c.figure == key && c.pass))
                .count() as u64;
            // without any run's check (no run got as far), the table's bound and unit
            let (description, unit, bound, limit) = match tightest {
                Some(c) => (c.description.clone(), c.unit.clone(), c.bound, c.limit),
                None => (key.key().to_string(), key.unit().to_string(), l.bound, f64::NAN),
            };
            let value = fs.p9973;
            let mut notes = Vec::new();
            let value_ok = value.is_some_and(|v| bound.met(v, limit));
            if value.is_none() {
                notes.push("no value over the campaign".to_string());
            }
            if fs.runs_without_value > allowed {
                notes.push(format!(
                    "{} runs have no value, more than the {allowed} (0.27 % of {n}) a 99.73 % figure may leave out",
                    fs.runs_without_value
                ));
            }
            let check = CheckRecord {
                figure: key,
                description,
                unit,
                bound,
                limit: if limit.is_finite() { limit } else { 0.0 },
                value,
                pass: value_ok && fs.runs_without_value <= allowed,
            };
            CampaignCheck {
                check,
                runs_pass,
                pass_rate: if n > 0 { runs_pass as f64 / n as f64 } else { 0.0 },
                runs_without_value: fs.runs_without_value,
                note: (!notes.is_empty()).then(|| notes.join("; ")),
            }
        })
        .collect()
}

pub(super) fn summary_of(l: &Loaded) -> Summary {
    let r = &l.records;
    let figures: Vec<FigureSummary> = Figure::ALL.iter().map(|&f| figure_summary(f, l.pooled_of(f), r)).collect();
    let requirements = campaign_checks(r, &figures, Kind::Requirement);
    let goals = campaign_checks(r, &figures, Kind::Goal);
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
