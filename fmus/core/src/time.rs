//! Calendar epoch and time scales: UTC, TAI, TT, UT1 and the decimal year.
//!
//! The FMUs' time `t` is seconds since the epoch `epoch_jd`, a Julian date in UTC (default
//! [`DEFAULT_EPOCH_JD_UTC`] = 2461034.5 = 2025-12-25 00:00 UTC). An [`Epoch`] turns `t` into
//! the two-part Julian dates `(jd1, jd2)` that the IAU SOFA routines take (jd = jd1 + jd2; `jd1`
//! is the UTC midnight before the epoch, `jd2` a fraction of days, which keeps about 1 ns of
//! resolution over a run of years).
//!
//! **Scales and equations** (IAU SOFA through `sofars`, IERS Conventions 2010 ch. 5):
//! - `TAI(epoch) = UTC(epoch) + ΔAT`, with ΔAT = TAI − UTC of the epoch from the leap second
//!   table of SOFA's `iauDat` (`sofars::ts::utctai`; 37 s since 2017-01-01).
//! - `TAI(t) = TAI(epoch) + t`, `TT(t) = TAI(t) + 32.184 s` (`sofars::ts::taitt`).
//! - `UT1(t) = UT1(epoch) + t` with `UT1(epoch) = UTC(epoch) + dut1` (`sofars::ts::utcut1`).
//!
//! **Leap seconds.** `t` counts SI seconds (TAI seconds) from the epoch, and the TAI − UTC of
//! the epoch is used for the whole run. TT is therefore exact (continuous) also across a leap
//! second inside a run, and so is UT1 if `dut1` is read as UT1 − UTC *at the epoch*. Only the
//! UTC derived from `t` ([`Epoch::jd_utc_at`], [`Epoch::decimal_year`]) runs one second ahead of
//! the civil UTC after a leap second inserted during the run (irrelevant for IGRF). An epoch on
//! a day that ends with a leap second follows SOFA's convention for that day (its Julian-date
//! fraction spans 86 401 s).
//!
//! **UT1 over a run.** `UT1 − TAI` is held at its epoch value: the excess length of day
//! (≈ 1–2 ms/day) is not modelled, i.e. the Earth rotation angle drifts by ≈ 0.02″ per day of
//! run against the real Earth. Give `dut1` for the epoch (IERS Bulletin A).
//!
//! **Validity.** Epochs from 1900-01-01 00:00 (JD 2415020.5) to before 2100-01-01 00:00
//! (JD 2488069.5) UTC. Before 1960 UTC did not exist and SOFA takes TAI − UTC = 0 (TT wrong by
//! up to ≈ 30 s, since there the input is really UT); after 2017 the table knows no further leap
//! seconds (none announced as of this writing): 37 s is used for any later date.
//!
//! **Cost** (release build, x86-64, best of 3 on a loaded machine): [`Epoch::from_jd_utc`]
//! 0.2 µs, [`Epoch::jd_tt`] a few ns, [`Epoch::jd_ut1`] 0.2 µs (SOFA's `utcut1` at each call:
//! `EarthOrientation` keeps UT1 of the epoch instead), [`Epoch::decimal_year`] 0.04 µs.

use serde::{Deserialize, Serialize};
use sofars::cal::{cal2jd, jd2cal};
use sofars::ts::{dat, taitt, utctai, utcut1};

/// Seconds per day.
pub const DAY_S: f64 = 86_400.0;
/// J2000.0 (2000-01-01 12:00 TT) as a Julian date.
pub const JD_J2000: f64 = 2_451_545.0;
/// Days per Julian century.
pub const JULIAN_CENTURY_D: f64 = 36_525.0;
/// Default epoch: 2025-12-25 00:00 UTC.
pub const DEFAULT_EPOCH_JD_UTC: f64 = 2_461_034.5;
/// First epoch accepted: 1900-01-01 00:00 UTC.
pub const EPOCH_JD_UTC_MIN: f64 = 2_415_020.5;
/// Epochs must be before 2100-01-01 00:00 UTC.
pub const EPOCH_JD_UTC_END: f64 = 2_488_069.5;
/// TT − TAI [s].
pub const TT_MINUS_TAI_S: f64 = 32.184;

/// Julian centuries of TT since J2000.0 for a two-part TT Julian date.
pub fn centuries_since_j2000(jd_tt: (f64, f64)) -> f64 {
    ((jd_tt.0 - JD_J2000) + jd_tt.1) / JULIAN_CENTURY_D
}

/// The calendar epoch of a run, with its time scales resolved once.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Epoch {
    /// The epoch as given (UTC Julian date).
    jd_utc: f64,
    /// Two-part UTC Julian date of the epoch: midnight before it, and the day fraction.
    utc: (f64, f64),
    /// TAI − UTC at the epoch [s].
    tai_minus_utc_s: f64,
    /// Two-part TT Julian date of the epoch.
    tt: (f64, f64),
}

impl Epoch {
    /// The epoch from a UTC Julian date. Allowed: finite, from [`EPOCH_JD_UTC_MIN`]
    /// (1900-01-01 00:00 UTC) to before [`EPOCH_JD_UTC_END`] (2100-01-01 00:00 UTC).
    pub fn from_jd_utc(jd_utc: f64) -> Result<Self, String> {
        if !(jd_utc.is_finite() && (EPOCH_JD_UTC_MIN..EPOCH_JD_UTC_END).contains(&jd_utc)) {
            return Err(format!(
                "epoch_jd = {jd_utc}: must be a finite UTC Julian date from {EPOCH_JD_UTC_MIN} \
                 (1900-01-01 00:00 UTC) to before {EPOCH_JD_UTC_END} (2100-01-01 00:00 UTC)"
            ));
        }
        let utc1 = (jd_utc - 0.5).floor() + 0.5;
        let utc = (utc1, jd_utc - utc1);
        let tai = utctai(utc.0, utc.1).map_err(|s| format!("epoch_jd = {jd_utc}: UTC to TAI failed (SOFA {s})"))?;
        let tt = taitt(tai.0, tai.1).map_err(|s| format!("epoch_jd = {jd_utc}: TAI to TT failed (SOFA {s})"))?;
        let tai_minus_utc_s = jd2cal(utc.0, utc.1)
            .and_then(|(y, m, d, fd)| dat(y, m, d, fd))
            .map_err(|s| format!("epoch_jd = {jd_utc}: no TAI - UTC (SOFA {s})"))?;
        Ok(Epoch { jd_utc, utc, tai_minus_utc_s, tt })
    }

    /// The epoch as given (UTC Julian date).
    pub fn jd_utc(&self) -> f64 {
        self.jd_utc
    }

    /// TAI − UTC at the epoch, used for the whole run [s].
    pub fn tai_minus_utc_s(&self) -> f64 {
        self.tai_minus_utc_s
    }

    /// Two-part TT Julian date at `t_s` seconds (SI) after the epoch.
    pub fn jd_tt(&self, t_s: f64) -> (f64, f64) {
        (self.tt.0, self.tt.1 + t_s / DAY_S)
    }

    /// Two-part TAI Julian date at `t_s` seconds after the epoch.
    pub fn jd_tai(&self, t_s: f64) -> (f64, f64) {
        (self.tt.0, self.tt.1 - TT_MINUS_TAI_S / DAY_S + t_s / DAY_S)
    }

    /// Two-part UT1 Julian date at `t_s` seconds after the epoch, for `dut1_s` = UT1 − UTC at
    /// the epoch [s]. Falls back to UTC + dut1 if SOFA rejects the date (it does not for a
    /// validated epoch).
    pub fn jd_ut1(&self, t_s: f64, dut1_s: f64) -> (f64, f64) {
        let (u1, u2) = utcut1(self.utc.0, self.utc.1, dut1_s).unwrap_or((self.utc.0, self.utc.1 + dut1_s / DAY_S));
        (u1, u2 + t_s / DAY_S)
    }

    /// Two-part UTC Julian date at `t_s` after the epoch, with the epoch's TAI − UTC (no leap
    /// second inside the run, see the module docs).
    pub fn jd_utc_at(&self, t_s: f64) -> (f64, f64) {
        (self.utc.0, self.utc.1 + t_s / DAY_S)
    }

    /// Decimal year of UTC at `t_s` after the epoch: `year + (jd − jd(year-01-01 00:00)) /
    /// (days in the year)`, the convention of IGRF's secular variation (calendar years of 365
    /// or 366 days).
    pub fn decimal_year(&self, t_s: f64) -> f64 {
        let (d1, d2) = self.jd_utc_at(t_s);
        let Ok((year, _, _, _)) = jd2cal(d1, d2) else {
            // Only for |t| beyond ~10^14 s: a Julian-year extrapolation.
            return 2000.0 + ((d1 - JD_J2000) + d2 + 0.5) / 365.25;
        };
        match (cal2jd(year, 1, 1), cal2jd(year + 1, 1, 1)) {
            (Ok((a1, a2)), Ok((_, b2))) => year as f64 + ((d1 - a1 - a2) + d2) / (b2 - a2),
            _ => 2000.0 + ((d1 - JD_J2000) + d2 + 0.5) / 365.25,
        }
    }
}

impl Default for Epoch {
    /// 2025-12-25 00:00 UTC.
    fn default() -> Self {
        Epoch::from_jd_utc(DEFAULT_EPOCH_JD_UTC).expect("the default epoch is valid")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jd(p: (f64, f64)) -> f64 {
        p.0 + p.1
    }

    /// Truth: TAI − UTC from the IERS Bulletin C history (32 s in 1999–2005, 37 s since
    /// 2017-01-01) and TT = TAI + 32.184 s by definition.
    #[test]
    fn tt_of_known_epochs() {
        let e = Epoch::default();
        assert_eq!(e.tai_minus_utc_s(), 37.0);
        let tt = e.jd_tt(0.0);
        assert_eq!(tt.0, 2_461_034.5);
        assert!((tt.1 * DAY_S - 69.184).abs() < 1e-6);
        let e = Epoch::from_jd_utc(2_451_545.0).unwrap();
        assert!((e.tai_minus_utc_s() - 32.0).abs() < 1e-6);
        assert!(((jd(e.jd_tt(0.0)) - 2_451_545.0) * DAY_S - 64.184).abs() < 1e-4);
        // 1977-01-01: 16 s.
        let e = Epoch::from_jd_utc(2_443_144.5).unwrap();
        assert!((e.tai_minus_utc_s() - 16.0).abs() < 1e-6);
    }

    /// A run across the leap second at the end of 2016: 2016-12-31 00:00 UTC + 86 460 SI seconds
    /// is 2017-01-01 00:00:59 UTC (23:59:60 existed). Truth: SOFA's UTC -> TT of that civil
    /// time, computed directly.
    #[test]
    fn tt_continuous_across_a_leap_second() {
        let e = Epoch::from_jd_utc(2_457_753.5).unwrap();
        assert_eq!(e.tai_minus_utc_s(), 36.0);
        let tai = utctai(2_457_754.5, 59.0 / DAY_S).unwrap();
        let tt = taitt(tai.0, tai.1).unwrap();
        let ours = e.jd_tt(86_460.0);
        assert!((((ours.0 - tt.0) + (ours.1 - tt.1)) * DAY_S).abs() < 1e-5);
        // The run's UTC is one second ahead of the civil UTC after the leap second (documented).
        let utc = e.jd_utc_at(86_460.0);
        assert!((((utc.0 - 2_457_754.5) + utc.1) * DAY_S - 60.0).abs() < 1e-5);
        // An epoch inside the leap-second day, in SOFA's quasi-JD (that day spans 86 401 s)
        let (u1, u2) = sofars::ts::dtf2d("UTC", 2016, 12, 31, 23, 59, 0.0).unwrap();
        let e = Epoch::from_jd_utc(u1 + u2).unwrap();
        assert_eq!(e.tai_minus_utc_s(), 36.0);
        let ours = e.jd_tt(120.0);
        assert!((((ours.0 - tt.0) + (ours.1 - tt.1)) * DAY_S).abs() < 1e-4);
    }

    /// Truth: UT1 = UTC + dut1 by definition (no leap second on the day).
    #[test]
    fn ut1_from_dut1() {
        let e = Epoch::default();
        let u = e.jd_ut1(3600.0, -0.123);
        assert!((((u.0 - 2_461_034.5) + u.1) * DAY_S - (3600.0 - 0.123)).abs() < 1e-5);
    }

    /// Truth: calendar arithmetic (2025 has 365 days, 2024 has 366; 2024-07-02 00:00 is day
    /// 183.0 elapsed = half of 2024).
    #[test]
    fn decimal_year_of_calendar_dates() {
        let e = Epoch::default();
        assert!((e.decimal_year(0.0) - (2025.0 + 358.0 / 365.0)).abs() < 1e-12);
        assert!((e.decimal_year(7.0 * DAY_S) - 2026.0).abs() < 1e-12);
        assert!((e.decimal_year(7.0 * DAY_S + 36.5 * DAY_S) - 2026.1).abs() < 1e-12);
        let e = Epoch::from_jd_utc(2_460_493.5).unwrap(); // 2024-07-02 00:00
        assert!((e.decimal_year(0.0) - 2024.5).abs() < 1e-12);
    }

    #[test]
    fn invalid_epochs_are_rejected_with_the_allowed_range() {
        for bad in [f64::NAN, f64::INFINITY, 2_415_020.0, EPOCH_JD_UTC_END, 0.0, -1e9] {
            let err = Epoch::from_jd_utc(bad).unwrap_err();
            assert!(err.contains("1900-01-01") && err.contains("2100-01-01"), "{err}");
        }
        assert!(Epoch::from_jd_utc(EPOCH_JD_UTC_MIN).is_ok());
        assert!(Epoch::from_jd_utc(EPOCH_JD_UTC_END - 1e-3).is_ok());
    }

    #[test]
    fn centuries_of_j2000_and_a_century_later() {
        assert_eq!(centuries_since_j2000((JD_J2000, 0.0)), 0.0);
        assert!((centuries_since_j2000((2_400_000.5, 88_069.5)) - 1.0).abs() < 1e-15);
    }
}
