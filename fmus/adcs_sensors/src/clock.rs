//! Sample instants of a periodic sensor, counted in integer ticks.
//!
//! Sample `k` happens at `t_start + k·T`, computed by one multiplication (never by summing
//! periods), so a 5 Hz sensor never drifts against any communication step. A sample is due
//! at a communication point `t` when `t_start + k·T ≤ t + ε`, with
//! `ε = TIME_REL_TOL · max(T, |t|)`: the tolerance absorbs the rounding of a master that
//! sums its steps (0.1 + 0.1 lands on 0.2), and is far too small (1e-10 of the period or
//! of the time) to move a sample by any physically meaningful amount.

use serde::{Deserialize, Serialize};

/// Relative tolerance of the "sample is due" test (see the module documentation).
pub const TIME_REL_TOL: f64 = 1e-10;

/// Deserialised through [`ClockFields`] (the same fields, the same bytes): a restored clock
/// whose period is not a finite number > 0 or whose instants are not finite is refused, since
/// `take_due` would never stop taking samples (an FMU state altered with its checksum redone).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(try_from = "ClockFields")]
pub struct SampleClock {
    period_s: f64,
    t_start_s: f64,
    /// Index of the next sample to take.
    next_k: u64,
}

/// The fields of a [`SampleClock`] as serialised, before the checks.
#[derive(Deserialize)]
struct ClockFields {
    period_s: f64,
    t_start_s: f64,
    next_k: u64,
}

impl TryFrom<ClockFields> for SampleClock {
    type Error = String;
    fn try_from(f: ClockFields) -> Result<Self, String> {
        let c = SampleClock { period_s: f.period_s, t_start_s: f.t_start_s, next_k: f.next_k };
        if !(c.period_s.is_finite() && c.period_s > 0.0) {
            return Err(format!("sample clock refused: period {} s, must be a finite number > 0", c.period_s));
        }
        if !(c.t_start_s.is_finite() && c.time_of(c.next_k).is_finite()) {
            return Err(format!(
                "sample clock refused: start {} s, next sample {}: the sample instants must be finite",
                c.t_start_s, c.next_k
            ));
        }
        Ok(c)
    }
}

impl SampleClock {
    pub fn new(period_s: f64) -> Self {
        SampleClock { period_s, t_start_s: 0.0, next_k: 0 }
    }

    /// Back to "no sample taken", with sample 0 at `t_start_s`.
    pub fn restart(&mut self, t_start_s: f64) {
        self.t_start_s = t_start_s;
        self.next_k = 0;
    }

    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// Instant of sample `k` [s].
    #[inline]
    pub fn time_of(&self, k: u64) -> f64 {
        self.t_start_s + k as f64 * self.period_s
    }

    /// Index of the next sample to take (the number taken so far).
    pub fn next_index(&self) -> u64 {
        self.next_k
    }

    /// Refuses a restored clock that is not the one `fresh` (the clock its parameters and start
    /// time give) would be at communication point `t`: another period or start, or a next sample
    /// that is not the first after `t` (within a thousandth of the period and a few ulps of `t`).
    /// A clock started long before `t` would take every sample since its start in one step.
    pub fn check_restored(&self, fresh: &SampleClock, t: f64, name: &str) -> Result<(), String> {
        if self.period_s != fresh.period_s || self.t_start_s != fresh.t_start_s {
            return Err(format!(
                "the {name} clock (period {} s, start {} s) is not that of its parameters (period {} s, start {} s)",
                self.period_s, self.t_start_s, fresh.period_s, fresh.t_start_s
            ));
        }
        // take_due's own tolerance is at most 1e-3 T; a few ulps of t on top for the rounding
        let tol = 1e-3 * self.period_s + 4.0 * f64::EPSILON * t.abs();
        let next = self.time_of(self.next_k);
        if !(next > t - tol && next <= t + self.period_s + tol) {
            return Err(format!(
                "the {name} clock's next sample at {next} s (sample {}) is not the first after the state's time {t} s",
                self.next_k
            ));
        }
        Ok(())
    }

    /// If the next sample is due at communication point `t`, returns its index and marks
    /// it taken. Call repeatedly to take every due sample in order.
    #[inline]
    pub fn take_due(&mut self, t: f64) -> Option<u64> {
        if !t.is_finite() {
            return None;
        }
        // Absorbs the rounding of a time summed from steps; capped at a thousandth of the
        // period so that a large absolute time (a start time in epoch seconds) cannot make a
        // sample early.
        let tol = (TIME_REL_TOL * self.period_s.max(t.abs())).min(1e-3 * self.period_s);
        if self.time_of(self.next_k) <= t + tol {
            let k = self.next_k;
            self.next_k += 1;
            Some(k)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: arithmetic. Summing 0.1 s steps, each communication point takes exactly the
    /// samples k·0.1 ≤ t, with no drift after 10⁵ steps (t accumulates ~1e-12 s of error).
    #[test]
    fn summed_steps_land_on_the_grid() {
        let mut c = SampleClock::new(0.1);
        assert_eq!(c.take_due(0.0), Some(0));
        assert_eq!(c.take_due(0.0), None);
        let mut t = 0.0f64;
        for i in 1..=100_000u64 {
            t += 0.1;
            assert_eq!(c.take_due(t), Some(i), "step {i}, t = {t:.17}");
            assert_eq!(c.take_due(t), None);
        }
    }

    /// Truth: arithmetic; a 1e-16 s sliver before a sample instant takes it (within
    /// tolerance) and the instant itself then takes nothing: no sample twice, none lost.
    /// Truth: the sample grid t_start + k·period; at a start time of 1.7e9 s (epoch seconds)
    /// only sample 0 is due at the start, sample 1 one period later.
    #[test]
    fn a_large_start_time_does_not_take_samples_early() {
        let mut c = SampleClock::new(0.1);
        let t0 = 1.7e9;
        c.restart(t0);
        assert_eq!(c.take_due(t0), Some(0));
        assert_eq!(c.take_due(t0), None);
        assert_eq!(c.take_due(t0 + 0.05), None);
        assert_eq!(c.take_due(t0 + 0.1), Some(1));
    }

    /// Issue 15: a restored clock (an FMU state with a recomputed checksum) whose period is not a
    /// finite number > 0 is refused; `take_due` would otherwise never stop. Valid clocks round-trip.
    #[test]
    fn a_restored_clock_with_a_bad_period_is_refused() {
        let mut c = SampleClock::new(0.1);
        c.restart(5.0);
        c.take_due(5.0);
        let bytes = postcard::to_stdvec(&c).unwrap();
        let back: SampleClock = postcard::from_bytes(&bytes).unwrap();
        assert_eq!((back.period_s(), back.time_of(1), back.next_index()), (0.1, 5.1, 1));
        for bad in [-0.1, 0.0, f64::NAN, f64::INFINITY] {
            let mut b = bytes.clone();
            b[..8].copy_from_slice(&bad.to_le_bytes());
            assert!(postcard::from_bytes::<SampleClock>(&b).is_err(), "period {bad}");
        }
    }

    #[test]
    fn slivers_take_each_sample_once() {
        let mut c = SampleClock::new(0.2);
        c.take_due(0.0);
        assert_eq!(c.take_due(0.2 - 1e-16), Some(1));
        assert_eq!(c.take_due(0.2), None);
        assert_eq!(c.take_due(0.2 + 1e-16), None);
        assert_eq!(c.take_due(0.3), None);
        assert_eq!(c.take_due(0.39), None);
        assert_eq!(c.take_due(0.1 + 0.1 + 0.1 + 0.1), Some(2));
        assert_eq!(c.take_due(f64::NAN), None);
    }

    /// Truth: arithmetic of the sample grid. A clock that took every sample due up to each
    /// communication point (0.1 s steps summed, from 0 s and from 1.7e9 s) passes its check at
    /// every point; a moved start (the forged state of issue 15: −1e5 s), another period, a
    /// next sample behind the time or more than a period ahead is refused.
    #[test]
    fn a_restored_clock_must_be_the_one_of_its_parameters() {
        for t0 in [0.0, 1.7e9] {
            let mut fresh = SampleClock::new(0.2);
            fresh.restart(t0);
            let mut c = fresh.clone();
            let mut t = t0;
            for k in 0..1000 {
                if k > 0 {
                    t += 0.1;
                }
                while c.take_due(t).is_some() {}
                assert_eq!(c.check_restored(&fresh, t, "test"), Ok(()), "t = {t}");
            }
            let mut moved = c.clone();
            moved.t_start_s = t0 - 1e5;
            assert!(moved.check_restored(&fresh, t, "test").unwrap_err().contains("not that of its parameters"));
            let mut period = c.clone();
            period.period_s = 0.25;
            assert!(period.check_restored(&fresh, t, "test").unwrap_err().contains("not that of its parameters"));
            let mut behind = c.clone();
            behind.next_k -= 3;
            assert!(behind.check_restored(&fresh, t, "test").unwrap_err().contains("not the first after"));
            let mut ahead = c.clone();
            ahead.next_k += 2;
            assert!(ahead.check_restored(&fresh, t, "test").unwrap_err().contains("not the first after"));
        }
    }
}
