//! Linear design of the pointing loop, one axis at a time (seed §7.1).
//!
//! Plant P(s) = 1/(J s²) (rigid axis, small angles, inertial target), controller
//! C(s) = kp + kd s (the PD on the estimated attitude and rate, estimator taken as ideal),
//! zero-order hold of the command over the sample time T, G_zoh(jω) = (1 − e^{−jωT})/(jωT),
//! and a pure loop delay d, e^{−jωd}. Open loop L = C G_zoh e^{−jωd} P, sensitivity
//! S = 1/(1 + L), complementary sensitivity T = L/(1 + L).
//!
//! Margins: the phase crossover ω₁₈₀ solves atan(kd ω/kp) = ω (T/2 + d) (the phase of L
//! is −π + atan(kd ω/kp) − ωT/2 − ωd below the first ZOH notch); GM = −20 log₁₀|L(jω₁₈₀)|
//! (the upper gain margin: with PD on a double integrator any gain reduction stays stable).
//! The gain crossover ω_c solves |L(jω_c)| = 1, PM = 180° + ∠L(jω_c). The bandwidth is the
//! first frequency where |T| falls below −3 dB.

use num_complex::Complex64;

/// Frequency responses and margins of one axis.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopAnalysis {
    pub omegas_rad_s: Vec<f64>,
    pub l: Vec<Complex64>,
    pub s: Vec<Complex64>,
    pub t: Vec<Complex64>,
    /// Upper gain margin [dB]; +∞ when the phase never reaches −180°.
    pub gain_margin_db: f64,
    /// Phase crossover frequency [rad/s] (NaN when none).
    pub phase_crossover_rad_s: f64,
    /// Phase margin [deg].
    pub phase_margin_deg: f64,
    /// Gain crossover frequency |L| = 1 [rad/s].
    pub crossover_rad_s: f64,
    /// −3 dB bandwidth of T [rad/s].
    pub bandwidth_rad_s: f64,
}

struct Axis {
    j: f64,
    kp: f64,
    kd: f64,
    ts: f64,
    delay: f64,
}

impl Axis {
    fn l(&self, w: f64) -> Complex64 {
        let jw = Complex64::new(0.0, w);
        let c = self.kp + self.kd * jw;
        let zoh = if self.ts > 0.0 { (1.0 - (-jw * self.ts).exp()) / (jw * self.ts) } else { Complex64::new(1.0, 0.0) };
        let delay = (-jw * self.delay).exp();
        c * zoh * delay / (self.j * jw * jw)
    }

    /// Unwrapped phase of L below the first ZOH notch [rad].
    fn phase(&self, w: f64) -> f64 {
        -std::f64::consts::PI + (self.kd * w).atan2(self.kp) - w * (0.5 * self.ts + self.delay)
    }
}

fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let f_lo = f(lo);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if (f(mid) > 0.0) == (f_lo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi / lo - 1.0 < 1e-14 {
            break;
        }
    }
    (lo * hi).sqrt()
}

/// L, S, T at `omegas_rad_s` and the margins of the loop 1/(J s²) with PD, ZOH and delay.
pub fn loop_analysis(
    inertia_axis_kg_m2: f64,
    kp: f64,
    kd: f64,
    sample_time_s: f64,
    delay_s: f64,
    omegas_rad_s: &[f64],
) -> LoopAnalysis {
    let ax = Axis { j: inertia_axis_kg_m2, kp, kd, ts: sample_time_s.max(0.0), delay: delay_s.max(0.0) };
    let l: Vec<Complex64> = omegas_rad_s.iter().map(|&w| ax.l(w)).collect();
    let s: Vec<Complex64> = l.iter().map(|l| 1.0 / (1.0 + l)).collect();
    let t: Vec<Complex64> = l.iter().map(|l| l / (1.0 + l)).collect();

    // upper end of the search: the first ZOH notch, or far above the crossover
    let w_top = if ax.ts > 0.0 { 2.0 * std::f64::consts::PI / ax.ts } else { 1e6 * (kd / ax.j + (kp / ax.j).sqrt()) };
    let w_bot = 1e-9 * (kp / kd).min((kp / ax.j).sqrt());
    // gain crossover: |L| decreases monotonically below the first notch
    let crossover = bisect(w_bot, w_top * (1.0 - 1e-9), |w| ax.l(w).norm().ln());
    let phase_margin_deg = (std::f64::consts::PI + ax.phase(crossover)).to_degrees();
    // phase crossover
    let lag = 0.5 * ax.ts + ax.delay;
    let (phase_crossover, gain_margin_db) = if lag > 0.0 && kd / kp > lag {
        let w180 = bisect(1e-6 * kp / kd, std::f64::consts::PI / (2.0 * lag), |w| (kd * w).atan2(kp) - w * lag);
        (w180, -20.0 * ax.l(w180).norm().log10())
    } else {
        (f64::NAN, f64::INFINITY)
    };
    // bandwidth: first fall of |T| below 1/√2 on a log scan from the crossover/100
    let t_mag = |w: f64| {
        let l = ax.l(w);
        (l / (1.0 + l)).norm()
    };
    let mut bandwidth = f64::NAN;
    let mut w_prev = crossover * 1e-2;
    let ratio = 10f64.powf(1.0 / 200.0);
    while w_prev < w_top {
        let w = w_prev * ratio;
        if t_mag(w) < std::f64::consts::FRAC_1_SQRT_2 {
            bandwidth = bisect(w_prev, w, |x| t_mag(x) - std::f64::consts::FRAC_1_SQRT_2);
            break;
        }
        w_prev = w;
    }
    LoopAnalysis {
        omegas_rad_s: omegas_rad_s.to_vec(),
        l,
        s,
        t,
        gain_margin_db,
        phase_crossover_rad_s: phase_crossover,
        phase_margin_deg,
        crossover_rad_s: crossover,
        bandwidth_rad_s: bandwidth,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::GncParams;

    /// Truth: for T = d = 0 the loop is the continuous PD on 1/(Js²): |L(jω_c)| = 1 solves
    /// J²ω⁴ = kp² + kd²ω², PM = atan(kd ω_c/kp), GM = ∞ (closed forms, 1e-9 relative).
    #[test]
    fn continuous_case_closed_form() {
        let (j, kp, kd) = (62.45, 0.16, 6.0);
        let la = loop_analysis(j, kp, kd, 0.0, 0.0, &[0.01, 0.1]);
        let x = (kd * kd + (kd.powi(4) + 4.0 * j * j * kp * kp).sqrt()) / (2.0 * j * j);
        let wc = x.sqrt();
        assert!((la.crossover_rad_s - wc).abs() < 1e-9 * wc);
        assert!((la.phase_margin_deg - (kd * wc / kp).atan().to_degrees()).abs() < 1e-7);
        assert!(la.gain_margin_db.is_infinite());
        // S + T = 1 at every frequency
        for k in 0..2 {
            assert!((la.s[k] + la.t[k] - 1.0).norm() < 1e-12);
        }
    }

    /// Truth: the Nyquist criterion for the default gains at T = 0.1 s and one step of delay:
    /// positive gain and phase margins on every axis (values printed for the README).
    #[test]
    fn default_gain_margins_positive() {
        let p = GncParams::default();
        for i in 0..3 {
            let j = p.inertia_b_kg_m2[(i, i)];
            let la = loop_analysis(j, p.kp[i], p.kd[i], 0.1, 0.1, &[1e-3, 1e-2, 1e-1, 1.0]);
            eprintln!(
                "axis {}: GM = {:.1} dB at {:.3} rad/s, PM = {:.1} deg at crossover {:.4} rad/s, bandwidth {:.4} rad/s",
                i + 1,
                la.gain_margin_db,
                la.phase_crossover_rad_s,
                la.phase_margin_deg,
                la.crossover_rad_s,
                la.bandwidth_rad_s
            );
            assert!(la.gain_margin_db > 6.0 && la.phase_margin_deg > 30.0, "axis {i}: {la:?}");
            assert!(la.bandwidth_rad_s > la.crossover_rad_s * 0.5);
            // phase at the crossover from the complex value agrees with the unwrapped phase
            let l = loop_analysis(j, p.kp[i], p.kd[i], 0.1, 0.1, &[la.crossover_rad_s]).l[0];
            assert!((l.norm() - 1.0).abs() < 1e-9);
            assert!((180.0 + l.arg().to_degrees() - la.phase_margin_deg).abs() < 1e-6);
        }
    }
}
