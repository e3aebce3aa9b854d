//! The mission figures, as one typed table: every figure (its key, unit, and whether a
//! campaign pools its samples) and every requirement and goal on it (bound, limit,
//! description), defined once here. `metrics.json`, `summary.json`, `campaign.csv`, the
//! reports and the plots iterate these tables; no figure is looked up by its name.

use crate::metrics::{Figures, MetricSettings, APE_REQUIREMENT_DEG, SATURATION_REL_TOL};
use serde::{Deserialize, Serialize};

/// A mission figure of a run (ICD.md "Mission figures").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Figure {
    DetumbleTime,
    HandoverTime,
    Ape,
    Rpe,
    AdError,
    RateError,
    RwHMaxAbs,
    MtqSaturatedFraction,
    ApeSettledTime,
}

/// How a campaign takes a figure: over the pooled samples of every run's evaluation window,
/// or one value per run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pooling {
    /// Pooled over samples; the index is the figure's series in `samples.bin` (and in
    /// [`crate::metrics::window_samples`]).
    Samples(usize),
    Runs,
}

impl Figure {
    /// Every figure, in the order of `summary.json`, `campaign.csv` and the reports.
    pub const ALL: [Figure; 9] = [
        Figure::DetumbleTime,
        Figure::HandoverTime,
        Figure::Ape,
        Figure::Rpe,
        Figure::AdError,
        Figure::RateError,
        Figure::RwHMaxAbs,
        Figure::MtqSaturatedFraction,
        Figure::ApeSettledTime,
    ];

    /// The pooled figures, in the order of their sample series.
    pub const POOLED: [Figure; 4] = [Figure::Ape, Figure::Rpe, Figure::AdError, Figure::RateError];

    /// The key in `metrics.json`, `summary.json`, `runs.jsonl` and `campaign.csv`.
    pub const fn key(self) -> &'static str {
        match self {
            Figure::DetumbleTime => "detumble_time_s",
            Figure::HandoverTime => "handover_time_s",
            Figure::Ape => "ape_p9973_deg",
            Figure::Rpe => "rpe_p9973_deg_s",
            Figure::AdError => "ad_error_p9973_deg",
            Figure::RateError => "rate_error_p9973_rad_s",
            Figure::RwHMaxAbs => "rw_h_max_abs_nms",
            Figure::MtqSaturatedFraction => "mtq_saturated_fraction",
            Figure::ApeSettledTime => "ape_settled_time_s",
        }
    }

    pub const fn unit(self) -> &'static str {
        match self {
            Figure::DetumbleTime | Figure::HandoverTime | Figure::ApeSettledTime => "s",
            Figure::Ape | Figure::AdError => "deg",
            Figure::Rpe => "deg/s",
            Figure::RateError => "rad/s",
            Figure::RwHMaxAbs => "N m s",
            Figure::MtqSaturatedFraction => "",
        }
    }

    pub const fn pooling(self) -> Pooling {
        match self {
            Figure::Ape => Pooling::Samples(0),
            Figure::Rpe => Pooling::Samples(1),
            Figure::AdError => Pooling::Samples(2),
            Figure::RateError => Pooling::Samples(3),
            _ => Pooling::Runs,
        }
    }

    /// The figure's value in a run's [`Figures`].
    pub fn of(self, f: &Figures) -> Option<f64> {
        match self {
            Figure::DetumbleTime => f.detumble_time_s,
            Figure::HandoverTime => f.handover_time_s,
            Figure::Ape => f.ape_p9973_deg,
            Figure::Rpe => f.rpe_p9973_deg_s,
            Figure::AdError => f.ad_error_p9973_deg,
            Figure::RateError => f.rate_error_p9973_rad_s,
            Figure::RwHMaxAbs => f.rw_h_max_abs_nms,
            Figure::MtqSaturatedFraction => f.mtq_saturated_fraction,
            Figure::ApeSettledTime => f.ape_settled_time_s,
        }
    }

    /// Where the figure stands in [`Figure::ALL`].
    pub fn index(self) -> usize {
        Figure::ALL.iter().position(|&f| f == self).expect("every figure is in ALL")
    }

    /// The figure of a key, for reading files back.
    pub fn from_key(key: &str) -> Option<Figure> {
        Figure::ALL.into_iter().find(|f| f.key() == key)
    }
}

impl std::fmt::Display for Figure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

impl Serialize for Figure {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.key())
    }
}

impl<'de> Deserialize<'de> for Figure {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Figure, D::Error> {
        let key = String::deserialize(d)?;
        Figure::from_key(&key).ok_or_else(|| serde::de::Error::custom(format!("unknown figure `{key}`")))
    }
}

/// How a value must compare with its limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Bound {
    #[serde(rename = "<")]
    Below,
    #[serde(rename = "<=")]
    AtMost,
}

impl Bound {
    /// Whether a finite `v` meets `limit` (NaN and infinities never do).
    pub fn met(self, v: f64, limit: f64) -> bool {
        v.is_finite()
            && match self {
                Bound::Below => v < limit,
                Bound::AtMost => v <= limit,
            }
    }

    /// The sign as the reports print it.
    pub fn symbol(self) -> &'static str {
        match self {
            Bound::Below => "<",
            Bound::AtMost => "≤",
        }
    }
}

/// A seed requirement of MISSION.md, or one of our goals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Requirement,
    Goal,
}

/// What a check says when its figure has no value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Missing {
    NeverDetumbled,
    NoHandover,
    /// The evaluation window's note (no handover, or the run ends before the window).
    Window,
    NoSamples,
}

/// One requirement or goal: the figure, the bound, the limit and the description (both may
/// depend on the run's settings: the orbital period, the wheel's limit).
pub struct Limit {
    pub figure: Figure,
    pub kind: Kind,
    pub bound: Bound,
    limit: fn(&MetricSettings) -> f64,
    description: fn(&MetricSettings) -> String,
    missing: Missing,
}

impl Limit {
    pub fn limit(&self, s: &MetricSettings) -> f64 {
        (self.limit)(s)
    }

    pub fn description(&self, s: &MetricSettings) -> String {
        (self.description)(s)
    }

    /// The note of a check whose figure has no value.
    pub fn missing_note(&self, f: &Figures) -> String {
        match self.missing {
            Missing::NeverDetumbled => "‖ω‖ never reached the threshold within the run".into(),
            Missing::NoHandover => "no handover within the run".into(),
            Missing::Window => f.window_note.clone().unwrap_or_else(|| "no samples".into()),
            Missing::NoSamples => "no samples".into(),
        }
    }
}

/// The wheel's momentum limit as a strict bound: at the limit (within
/// [`SATURATION_REL_TOL`]) counts as saturated.
fn wheel_limit(s: &MetricSettings) -> f64 {
    s.rw_h_limit_nms * (1.0 - SATURATION_REL_TOL)
}

/// The seed requirements of MISSION.md, in the order of the reports.
pub const REQUIREMENTS: [Limit; 5] = [
    Limit {
        figure: Figure::DetumbleTime,
        kind: Kind::Requirement,
        bound: Bound::AtMost,
        limit: |s| 3.0 * s.orbit_period_s,
        description: |_| "detumbling, true ‖ω‖ ≤ 0.05 rad/s, within 3 orbits".into(),
        missing: Missing::NeverDetumbled,
    },
    Limit {
        figure: Figure::Ape,
        kind: Kind::Requirement,
        bound: Bound::Below,
        limit: |_| APE_REQUIREMENT_DEG,
        description: |_| "APE 3σ (true attitude vs target) after settling".into(),
        missing: Missing::Window,
    },
    Limit {
        figure: Figure::Rpe,
        kind: Kind::Requirement,
        bound: Bound::Below,
        limit: |_| 0.05,
        description: |_| "RPE 3σ (true ‖ω‖ while pointing) after settling".into(),
        missing: Missing::Window,
    },
    Limit {
        figure: Figure::AdError,
        kind: Kind::Requirement,
        bound: Bound::Below,
        limit: |_| 1.0,
        description: |_| "attitude determination error 3σ (MEKF vs truth) after settling".into(),
        missing: Missing::Window,
    },
    Limit {
        figure: Figure::RwHMaxAbs,
        kind: Kind::Requirement,
        bound: Bound::Below,
        limit: wheel_limit,
        description: |s| {
            format!(
                "reaction wheel never saturated: max abs(h_rw) below its limit {} N m s",
                crate::format::num(s.rw_h_limit_nms)
            )
        },
        missing: Missing::NoSamples,
    },
];

/// Our goals on the default scenario (MISSION.md, last column), in the order of the reports.
pub const GOALS: [Limit; 7] = [
    Limit {
        figure: Figure::DetumbleTime,
        kind: Kind::Goal,
        bound: Bound::AtMost,
        limit: |s| 0.9 * s.orbit_period_s,
        description: |_| "detumbling within 0.9 orbit".into(),
        missing: Missing::NeverDetumbled,
    },
    Limit {
        figure: Figure::HandoverTime,
        kind: Kind::Goal,
        bound: Bound::AtMost,
        limit: |s| 1.75 * s.orbit_period_s,
        description: |_| "handover (mode POINTING) within 1.75 orbits".into(),
        missing: Missing::NoHandover,
    },
    Limit {
        figure: Figure::Ape,
        kind: Kind::Goal,
        bound: Bound::Below,
        limit: |_| 0.5,
        description: |_| "APE 3σ below 0.5°".into(),
        missing: Missing::Window,
    },
    Limit {
        figure: Figure::Rpe,
        kind: Kind::Goal,
        bound: Bound::Below,
        limit: |_| 0.005,
        description: |_| "RPE 3σ below 0.005 °/s".into(),
        missing: Missing::Window,
    },
    Limit {
        figure: Figure::AdError,
        kind: Kind::Goal,
        bound: Bound::Below,
        limit: |_| 0.01,
        description: |_| "attitude determination error 3σ below 0.01°".into(),
        missing: Missing::Window,
    },
    Limit {
        figure: Figure::RateError,
        kind: Kind::Goal,
        bound: Bound::Below,
        limit: |_| 1e-5,
        description: |_| "rate estimation error 3σ below 1e-5 rad/s (gyro-less)".into(),
        missing: Missing::Window,
    },
    Limit {
        figure: Figure::RwHMaxAbs,
        kind: Kind::Goal,
        bound: Bound::Below,
        limit: wheel_limit,
        description: |_| "wheel never saturated (momentum bounded by magnetic unloading)".into(),
        missing: Missing::NoSamples,
    },
];

/// The requirements or the goals.
pub fn limits(kind: Kind) -> &'static [Limit] {
    match kind {
        Kind::Requirement => &REQUIREMENTS,
        Kind::Goal => &GOALS,
    }
}

/// One requirement or goal checked against a figure.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    pub figure: Figure,
    pub description: String,
    pub unit: &'static str,
    pub bound: Bound,
    pub limit: f64,
    pub value: Option<f64>,
    pub pass: bool,
    /// Why there is no value, when there is none.
    pub note: Option<String>,
}

/// A [`Limit`] of the figures' table checked against a run's figures.
pub fn check(l: &Limit, f: &Figures, s: &MetricSettings) -> Check {
    let value = l.figure.of(f);
    let limit = l.limit(s);
    let pass = value.is_some_and(|v| l.bound.met(v, limit));
    let note = match value {
        None => Some(l.missing_note(f)),
        Some(v) if !v.is_finite() => Some(format!("value is {v}")),
        _ => None,
    };
    Check {
        figure: l.figure,
        description: l.description(s),
        unit: l.figure.unit(),
        bound: l.bound,
        limit,
        value,
        pass,
        note,
    }
}

/// The seed requirements of MISSION.md, checked.
pub fn requirements(f: &Figures, s: &MetricSettings) -> Vec<Check> {
    limits(Kind::Requirement).iter().map(|l| check(l, f, s)).collect()
}

/// Our goals on the default scenario (MISSION.md, last column), checked.
pub fn goals(f: &Figures, s: &MetricSettings) -> Vec<Check> {
    limits(Kind::Goal).iter().map(|l| check(l, f, s)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_read_back() {
        for f in Figure::ALL {
            assert_eq!(Figure::from_key(f.key()), Some(f));
            assert_eq!(Figure::ALL[f.index()], f);
            assert_eq!(serde_json::to_string(&f).unwrap(), format!("\"{}\"", f.key()));
            assert_eq!(serde_json::from_str::<Figure>(&format!("\"{}\"", f.key())).unwrap(), f);
        }
        assert!(serde_json::from_str::<Figure>("\"speed\"").is_err());
        for (k, f) in Figure::POOLED.into_iter().enumerate() {
            assert_eq!(f.pooling(), Pooling::Samples(k));
        }
        assert_eq!(Figure::ALL.iter().filter(|f| f.pooling() != Pooling::Runs).count(), Figure::POOLED.len());
    }

    #[test]
    fn bounds() {
        assert!(Bound::Below.met(1.0, 2.0) && !Bound::Below.met(2.0, 2.0));
        assert!(Bound::AtMost.met(2.0, 2.0) && !Bound::AtMost.met(f64::NAN, 2.0));
        assert!(!Bound::Below.met(f64::NEG_INFINITY, 2.0));
        assert_eq!(serde_json::to_string(&Bound::AtMost).unwrap(), "\"<=\"");
        assert_eq!(serde_json::from_str::<Bound>("\"<\"").unwrap(), Bound::Below);
    }

    #[test]
    fn each_table_names_each_figure_once() {
        for kind in [Kind::Requirement, Kind::Goal] {
            let l = limits(kind);
            assert!(l.iter().all(|x| x.kind == kind));
            for (i, a) in l.iter().enumerate() {
                assert!(l[i + 1..].iter().all(|b| b.figure != a.figure), "{:?} twice", a.figure);
            }
        }
    }
}
