//! The campaign's plots, `report.md` and the summary printed on the terminal.

use super::record::RunRecord;
use super::shard::{io_err, Loaded};
use super::summary::{allowed_missing, CampaignCheck, Summary};
use crate::figures::{limits, Figure, Kind, Pooling};
use crate::format::num;
use crate::metrics::P_3SIGMA;
use crate::plots::{self, Axis, Panel, Series, COLORS, GREY, RED};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------------------------------
// plots and report

pub(super) fn limits_of(s: &Summary, key: Figure) -> (Option<&CampaignCheck>, Option<&CampaignCheck>) {
    (s.requirements.iter().find(|c| c.check.figure == key), s.goals.iter().find(|c| c.check.figure == key))
}

/// At most `m` points of the empirical CDF of sorted `x`, denser in the top 1 %.
pub(super) fn ecdf_points(x: &[f64], m: usize) -> Vec<(f64, f64)> {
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
pub(super) fn histogram(x: &[f64], axis: &Axis, bins: usize) -> Vec<(f64, f64)> {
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

pub(super) fn campaign_plots(dir: &Path, s: &Summary, l: &Loaded) -> Result<Vec<PathBuf>, crate::Error> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let mut files = Vec::new();
    for (fi, &key) in Figure::ALL.iter().enumerate() {
        let unit = key.unit();
        let is_pooled = matches!(key.pooling(), Pooling::Samples(_));
        let per_run: Vec<f64>;
        let all: &[f64] = match l.pooled_of(key) {
            Some(p) => p,
            None => {
                let mut v: Vec<f64> = l.records.iter().filter_map(|r| r.value(key)).collect();
                v.sort_unstable_by(f64::total_cmp);
                per_run = v;
                &per_run
            }
        };
        // sorted by the total order: the finite values are one run in the middle
        let values = &all[all.partition_point(|v| !v.is_finite() && v.is_sign_negative())..];
        let values = &values[..values.partition_point(|v| v.is_finite())];
        let fs = &s.figures[fi];
        let (req, goal) = limits_of(s, key);
        let mut refs: Vec<f64> = Vec::new();
        refs.extend(values.first());
        refs.extend(values.last());
        refs.extend(req.map(|c| c.check.limit));
        refs.extend(goal.map(|c| c.check.limit));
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
            vl.push((c.check.limit, format!("requirement {} {}", num(c.check.limit), unit), RED));
        }
        if let Some(c) = goal {
            vl.push((c.check.limit, format!("goal {} {}", num(c.check.limit), unit), COLORS[2]));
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

pub(super) fn val(x: Option<f64>, unit: &str) -> String {
    x.map_or("—".into(), |v| format!("{} {unit}", num(v)).trim_end().to_string())
}

pub(super) fn check_row(c: Option<&CampaignCheck>, n: u64) -> (String, String, String) {
    match c {
        None => ("—".into(), "".into(), "".into()),
        Some(c) => (
            format!("{} {} {}", c.check.bound.symbol(), num(c.check.limit), c.check.unit),
            if c.check.pass { "**pass**".into() } else { "**FAIL**".into() },
            format!("{} / {n} ({} %)", c.runs_pass, num(100.0 * c.pass_rate)),
        ),
    }
}

/// One row of the report's settling-time table: what a settling time S would give, from each
/// run's handover, APE-settled and end times alone (no re-run).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct SettlingRow {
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
pub(super) fn settling_rows(records: &[RunRecord], ss: &[f64]) -> Vec<SettlingRow> {
    ss.iter()
        .map(|&settling_s| {
            let (mut without, mut acquiring, mut bad, mut total) = (0u64, 0u64, 0.0f64, 0.0f64);
            for r in records {
                let f = &r.figures;
                let start = f.get(Figure::HandoverTime).map(|h| h + settling_s);
                match start {
                    Some(t0) if r.ok() && r.completed && t0 < r.sim_time_s => {
                        let settled = f.get(Figure::ApeSettledTime).unwrap_or(f64::INFINITY);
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

/// The campaign's `report.md`, section by section.
pub(super) fn report_md(s: &Summary, l: &Loaded, dirs: &[PathBuf], plots: &[PathBuf]) -> String {
    let mut o = String::new();
    header(&mut o, s);
    requirements_table(&mut o, s);
    figures_table(&mut o, s);
    settling_table(&mut o, s, l);
    dispersions(&mut o, s);
    failed_runs(&mut o, s);
    shards_table(&mut o, s, l, dirs);
    definitions_and_plots(&mut o, plots);
    o
}

/// The title, the campaign's identity and the run counts.
fn header(o: &mut String, s: &Summary) {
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
}

/// The seed requirements at 99.73 % over the campaign, with the goals beside them.
fn requirements_table(o: &mut String, s: &Summary) {
    let n = s.runs.total;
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
    for key in limits(Kind::Goal).iter().map(|l| l.figure) {
        let f = &s.figures[key.index()];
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
            let _ = writeln!(o, "\n- `{}` ({}): {note}", ch.check.figure, ch.check.description);
        }
    }
}

/// Every figure over the campaign.
fn figures_table(o: &mut String, s: &Summary) {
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
}

/// What other settling times would give.
fn settling_table(o: &mut String, s: &Summary, l: &Loaded) {
    let c = &s.campaign;
    let n = s.runs.total;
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
}

/// The dispersions, as the campaign file set them.
fn dispersions(o: &mut String, s: &Summary) {
    let c = &s.campaign;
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
}

/// The failed runs (the first 100).
fn failed_runs(o: &mut String, s: &Summary) {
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
}

/// Where the shards ran, and their wall times.
fn shards_table(o: &mut String, s: &Summary, l: &Loaded, dirs: &[PathBuf]) {
    let n = s.runs.total;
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
}

/// The definitions, and the plots.
fn definitions_and_plots(o: &mut String, plots: &[PathBuf]) {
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
        let w = list.iter().map(|c| c.check.description.chars().count()).max().unwrap_or(10);
        for cc in list {
            let c = &cc.check;
            let pad = w.saturating_sub(c.description.chars().count());
            let _ = writeln!(
                o,
                "  {}{}  {:<22} {} {:<18} {}  ({} % of runs){}",
                c.description,
                " ".repeat(pad),
                val(c.value, &c.unit),
                c.bound.symbol(),
                format!("{} {}", num(c.limit), c.unit),
                if c.pass { "pass" } else { "FAIL" },
                num(100.0 * cc.pass_rate),
                cc.note.as_ref().map_or(String::new(), |n| format!("  ({n})"))
            );
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::RunFigures;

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
            figures: RunFigures::default()
                .with(crate::figures::Figure::HandoverTime, handover)
                .with(crate::figures::Figure::ApeSettledTime, settled),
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
}
