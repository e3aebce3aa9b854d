//! The record of one run of a campaign: its figures, checks and inputs, as runs.jsonl holds it.

use crate::campaign::CaseInputs;
use crate::figures::{Bound, Check, Figure};
use crate::metrics;
use crate::mission::RunReport;
use serde::ser::SerializeStruct;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A requirement or goal of one run, as recorded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckRecord {
    pub figure: Figure,
    pub description: String,
    pub unit: String,
    pub bound: Bound,
    pub limit: f64,
    pub value: Option<f64>,
    pub pass: bool,
}

impl CheckRecord {
    pub(super) fn of(c: &Check) -> CheckRecord {
        CheckRecord {
            figure: c.figure,
            description: c.description.clone(),
            unit: c.unit.to_string(),
            bound: c.bound,
            limit: c.limit,
            value: c.value.filter(|v| v.is_finite()),
            pass: c.pass,
        }
    }
}

/// The figures of one run (None: not reached, no sample, or NaN), one per [`Figure::ALL`],
/// and the evaluation window. In `runs.jsonl` an object with the figures' keys, in the
/// table's order, then `window_start_s` and `window_samples`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunFigures {
    values: [Option<f64>; Figure::ALL.len()],
    pub window_start_s: Option<f64>,
    pub window_samples: u64,
}

impl RunFigures {
    /// The finite figures of a run's [`metrics::Figures`].
    pub fn of(f: &metrics::Figures) -> RunFigures {
        RunFigures {
            values: Figure::ALL.map(|x| finite(x.of(f))),
            window_start_s: finite(f.window_start_s),
            window_samples: f.window_samples as u64,
        }
    }

    pub fn get(&self, f: Figure) -> Option<f64> {
        self.values[f.index()]
    }

    /// The same figures with `f` set to `v`.
    pub fn with(mut self, f: Figure, v: Option<f64>) -> RunFigures {
        self.values[f.index()] = v;
        self
    }
}

impl Serialize for RunFigures {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut st = s.serialize_struct("RunFigures", Figure::ALL.len() + 2)?;
        for (f, v) in Figure::ALL.iter().zip(&self.values) {
            st.serialize_field(f.key(), v)?;
        }
        st.serialize_field("window_start_s", &self.window_start_s)?;
        st.serialize_field("window_samples", &self.window_samples)?;
        st.end()
    }
}

impl<'de> Deserialize<'de> for RunFigures {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<RunFigures, D::Error> {
        use serde::de::Error;
        let mut m = BTreeMap::<String, serde_json::Value>::deserialize(d)?;
        let mut take = |k: &str| -> Result<Option<f64>, D::Error> {
            match m.remove(k) {
                None | Some(serde_json::Value::Null) => Ok(None),
                Some(v) => v.as_f64().map(Some).ok_or_else(|| D::Error::custom(format!("`{k}` = {v} is not a number"))),
            }
        };
        let mut r = RunFigures::default();
        for f in Figure::ALL {
            r.values[f.index()] = take(f.key())?;
        }
        r.window_start_s = take("window_start_s")?;
        r.window_samples = match m.remove("window_samples") {
            Some(v) => v.as_u64().ok_or_else(|| D::Error::custom(format!("`window_samples` = {v} is not a count")))?,
            None => 0,
        };
        match m.keys().next() {
            Some(k) => Err(D::Error::custom(format!("unknown figure `{k}`"))),
            None => Ok(r),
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
    pub fn value(&self, f: Figure) -> Option<f64> {
        if self.completed {
            self.figures.get(f).filter(|v| v.is_finite())
        } else {
            None
        }
    }

    pub(super) fn failed(index: u64, inputs: Option<CaseInputs>, reason: String) -> RunRecord {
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

pub(super) fn finite(x: Option<f64>) -> Option<f64> {
    x.filter(|v| v.is_finite())
}

/// The record of a finished run, and its window samples (APE, RPE, AD, rate error).
pub fn record_of(index: u64, inputs: Option<CaseInputs>, r: &RunReport) -> (RunRecord, [Vec<f64>; 4]) {
    let mut samples: [Vec<f64>; 4] = Default::default();
    let figures = r.figures.as_ref().map(RunFigures::of).unwrap_or_default();
    if let (true, Some(s)) = (r.completed, &r.settings) {
        let (_, _, window) = metrics::evaluation_window(&r.trajectory, s);
        samples = metrics::window_samples(&r.trajectory, &window);
    }
    let end = r.trajectory.t_s.last().copied().unwrap_or(r.sim_time_s);
    let reason = if let Some(f) = &r.failure {
        Some(f.message.clone())
    } else if r.figures.is_none() {
        Some(format!("no mission figures: {}", r.metrics_note.as_deref().unwrap_or("unknown reason")))
    } else if figures.get(Figure::DetumbleTime).is_none() {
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
