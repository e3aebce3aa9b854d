//! Mode manager: DETUMBLE (1) → POINTING (2) when the estimated rate stays below the
//! handover threshold for the dwell time and the MEKF has converged; POINTING → DETUMBLE
//! as a fallback when the estimated rate exceeds `pointing_exit_rate` or the MEKF is lost.

use serde::{Deserialize, Serialize};

/// The GNC mode (the ICD's `mode` output).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    Detumble = 1,
    Pointing = 2,
}

/// What the mode logic looks at, all from measurements (the MEKF), never truth.
#[derive(Clone, Copy, Debug)]
pub struct ModeInputs {
    pub mekf_initialised: bool,
    /// ‖ω_est‖ [rad/s].
    pub rate_est_rad_s: f64,
    /// 3√(tr P_αα) [rad].
    pub att_3sigma_rad: f64,
    /// 3√(tr P_ωω) [rad/s].
    pub rate_3sigma_rad_s: f64,
}

/// Thresholds (from `GncParams`).
#[derive(Clone, Copy, Debug)]
pub struct ModeThresholds {
    pub handover_rate_rad_s: f64,
    pub handover_dwell_s: f64,
    pub exit_rate_rad_s: f64,
    pub converged_att_rad: f64,
    pub converged_rate_rad_s: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModeManager {
    pub mode: Mode,
    /// Time the handover conditions have held without a break [s].
    pub dwell_s: f64,
}

impl Default for ModeManager {
    fn default() -> Self {
        ModeManager { mode: Mode::Detumble, dwell_s: 0.0 }
    }
}

impl ModeManager {
    /// Advances the logic by `h` seconds ending at time `t`; returns the reason of a switch.
    pub fn update(&mut self, t: f64, h: f64, inp: &ModeInputs, th: &ModeThresholds) -> Option<String> {
        let converged = inp.mekf_initialised
            && inp.att_3sigma_rad < th.converged_att_rad
            && inp.rate_3sigma_rad_s < th.converged_rate_rad_s;
        match self.mode {
            Mode::Detumble => {
                if converged && inp.rate_est_rad_s < th.handover_rate_rad_s {
                    self.dwell_s += h;
                } else {
                    self.dwell_s = 0.0;
                }
                if self.dwell_s >= th.handover_dwell_s && converged && inp.rate_est_rad_s < th.handover_rate_rad_s {
                    self.mode = Mode::Pointing;
                    self.dwell_s = 0.0;
                    return Some(format!(
                        "t = {t:.3} s: DETUMBLE -> POINTING: estimated rate {:.3e} rad/s < handover_rate {:.3e} rad/s \
                         for {:.1} s (handover_dwell), MEKF converged (3-sigma attitude {:.3e} rad < {:.3e}, \
                         3-sigma rate {:.3e} rad/s < {:.3e})",
                        inp.rate_est_rad_s,
                        th.handover_rate_rad_s,
                        th.handover_dwell_s,
                        inp.att_3sigma_rad,
                        th.converged_att_rad,
                        inp.rate_3sigma_rad_s,
                        th.converged_rate_rad_s
                    ));
                }
                None
            }
            Mode::Pointing => {
                let lost = !inp.mekf_initialised
                    || inp.att_3sigma_rad > 10.0 * th.converged_att_rad
                    || inp.rate_3sigma_rad_s > 10.0 * th.converged_rate_rad_s;
                if inp.rate_est_rad_s > th.exit_rate_rad_s || lost {
                    self.mode = Mode::Detumble;
                    self.dwell_s = 0.0;
                    return Some(if lost {
                        format!(
                            "t = {t:.3} s: POINTING -> DETUMBLE: MEKF lost (initialised {}, 3-sigma attitude {:.3e} rad, \
                             3-sigma rate {:.3e} rad/s, allowed 10x the convergence bounds)",
                            inp.mekf_initialised, inp.att_3sigma_rad, inp.rate_3sigma_rad_s
                        )
                    } else {
                        format!(
                            "t = {t:.3} s: POINTING -> DETUMBLE: estimated rate {:.3e} rad/s > pointing_exit_rate {:.3e} rad/s",
                            inp.rate_est_rad_s, th.exit_rate_rad_s
                        )
                    });
                }
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TH: ModeThresholds = ModeThresholds {
        handover_rate_rad_s: 5e-3,
        handover_dwell_s: 10.0,
        exit_rate_rad_s: 0.05,
        converged_att_rad: 1e-3,
        converged_rate_rad_s: 1e-3,
    };

    fn inp(rate: f64, att3: f64) -> ModeInputs {
        ModeInputs { mekf_initialised: true, rate_est_rad_s: rate, att_3sigma_rad: att3, rate_3sigma_rad_s: 1e-5 }
    }

    /// Truth: the scripted sequence of the handover rule (rate below threshold for the dwell,
    /// converged covariance), a break in the dwell restarts it, and the fallback on high rate.
    #[test]
    fn scripted_switching() {
        let mut m = ModeManager::default();
        assert_eq!(m.mode, Mode::Detumble);
        let h = 0.1;
        let mut t = 0.0;
        // fast: stays
        for _ in 0..200 {
            t += h;
            assert!(m.update(t, h, &inp(0.02, 1e-5), &TH).is_none());
        }
        // slow for 5 s, then a spike: dwell restarts
        for _ in 0..50 {
            t += h;
            assert!(m.update(t, h, &inp(1e-3, 1e-5), &TH).is_none());
        }
        t += h;
        assert!(m.update(t, h, &inp(6e-3, 1e-5), &TH).is_none());
        assert_eq!(m.dwell_s, 0.0);
        // slow but not converged: stays
        for _ in 0..200 {
            t += h;
            assert!(m.update(t, h, &inp(1e-3, 5e-3), &TH).is_none());
        }
        assert_eq!(m.mode, Mode::Detumble);
        // slow and converged for the dwell: switches at the 100th step (10 s)
        let mut switched_at = None;
        for k in 1..=150 {
            t += h;
            if let Some(reason) = m.update(t, h, &inp(1e-3, 1e-5), &TH) {
                assert!(reason.contains("DETUMBLE -> POINTING"), "{reason}");
                switched_at = Some(k);
            }
        }
        assert!(matches!(switched_at, Some(100) | Some(101)), "{switched_at:?}");
        assert_eq!(m.mode, Mode::Pointing);
        // slewing at 0.01 rad/s stays in pointing; 0.06 rad/s falls back
        t += h;
        assert!(m.update(t, h, &inp(0.01, 1e-5), &TH).is_none());
        t += h;
        let r = m.update(t, h, &inp(0.06, 1e-5), &TH).unwrap();
        assert!(r.contains("POINTING -> DETUMBLE"), "{r}");
        assert_eq!(m.mode, Mode::Detumble);
    }
}
