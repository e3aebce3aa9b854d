//! Momentum management: the wheel assist's budget in DETUMBLE, the momentum POINTING dumps
//! before its slew and what the wheel keeps, and the POINTING phases they drive (dump → slew →
//! fine pointing). All from the GNC's estimate ([`Estimate`]), never truth.

use crate::modes::Mode;
use crate::params::GncParams;
use crate::{bdot, mekf::Mekf, DUMP_MAX_ORBITS, SLEW_EXIT_FRACTION};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// clamp((x − x₀)/(x₁ − x₀), 0, 1): the share of a budget ramp (`detumble_assist_h`,
/// `detumble_assist_t`) reached at x.
fn ramp_fraction(x: f64, [x0, x1]: [f64; 2]) -> f64 {
    ((x - x0) / (x1 - x0)).clamp(0.0, 1.0)
}

/// What the momentum management reads of the GNC: its parameters, the MEKF and the wheel
/// tachometer (measurements only).
#[derive(Clone, Copy)]
pub struct Estimate<'a> {
    pub params: &'a GncParams,
    pub mekf: &'a Mekf,
    pub h_rw_nms: f64,
}

impl<'a> Estimate<'a> {
    pub fn new(params: &'a GncParams, mekf: &'a Mekf, h_rw_nms: f64) -> Self {
        Estimate { params, mekf, h_rw_nms }
    }

    /// The wheel assist's momentum budget for this detumbling [N m s], fixed at the first
    /// converged rate estimate from the system momentum then, H = ‖Jω_est + h_rw ẑ‖:
    /// `detumble_wheel_h_max` · clamp((H − H₀)/(H₁ − H₀), 0, 1) with (H₀, H₁) =
    /// `detumble_assist_h`, i.e. nothing below H₀, the full budget from H₁. A small tip-off is
    /// detumbled by the B-dot alone soon enough, and whatever the wheel takes must be dumped
    /// again in POINTING, less efficiently than the B-dot removes it.
    pub fn wheel_assist_budget(&self) -> f64 {
        let p = self.params;
        let h = (p.inertia_b_kg_m2 * self.mekf.omega_bn_b + self.h_rw_nms * Vector3::z()).norm();
        let b = p.detumble_wheel_h_max_nms;
        if !(b > 0.0 && h.is_finite()) {
            return 0.0;
        }
        b * ramp_fraction(h, p.detumble_assist_h_nms)
    }

    /// The wheel's momentum beyond its target and what it keeps, h_rw − unload_h_target − kept_z,
    /// with `kept_z` the second value of [`MomentumManager::momentum_to_dump`] [N m s].
    pub fn wheel_excess_nms(&self, kept_z: f64) -> f64 {
        self.h_rw_nms - self.params.unload_h_target_nms - kept_z
    }

    /// ΔH = Jω_est + (h_rw − unload_h_target)ẑ, body axes [N m s].
    fn momentum_error_b(&self) -> Vector3<f64> {
        let p = self.params;
        let w = if self.mekf.initialised { self.mekf.omega_bn_b } else { Vector3::zeros() };
        p.inertia_b_kg_m2 * w + (self.h_rw_nms - p.unload_h_target_nms) * Vector3::z()
    }

    /// ẑ_T, the target's Z axis in body axes: A_BN A_TNᵀ e₃.
    fn target_z_b(&self) -> Vector3<f64> {
        self.mekf.a_bn() * self.params.a_target_bn.transpose().column(2)
    }

    /// k of [`MomentumManager::momentum_to_dump`] from the present state (frozen at the
    /// handover in `kept_nms`).
    pub fn momentum_to_keep(&self) -> f64 {
        if !self.mekf.initialised {
            return 0.0;
        }
        let p = self.params;
        let z_t = self.target_z_b();
        let f = (5.0 * z_t.z).clamp(0.0, 1.0);
        f * self.momentum_error_b().dot(&z_t).clamp(-p.detumble_wheel_h_max_nms, p.detumble_wheel_h_max_nms)
    }
}

/// The state of the momentum management. The slew flag lives here too: the slew is the phase
/// after the dump, its allocation weight grows with the wheel's excess momentum, and its end
/// re-decides what the wheel keeps. (Serialised inside `Gnc` in this field order, which is the
/// order the fields had in `Gnc` before they were grouped: the postcard bytes are the same.)
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MomentumManager {
    /// POINTING is dumping the momentum before the slew (`pointing_unload_h`), since this time.
    pub dump_active: bool,
    pub dump_start_s: f64,
    /// POINTING is slewing (`slew_angle`): the allocation uses `alloc_slew_weight`.
    pub slewing: bool,
    /// The wheel assist's budget ([`Estimate::wheel_assist_budget`]), once the rate estimate has converged.
    pub assist_budget_nms: Option<f64>,
    /// Start of the present DETUMBLE (the start time, or the fallback from POINTING) [s].
    pub detumble_start_s: f64,
    /// The growth of the wheel assist's budget with the detumbling's duration has been reported.
    pub late_assist_reported: bool,
    /// The momentum the wheel keeps along ẑ_T in POINTING, decided at the handover.
    pub kept_nms: Option<f64>,
}

impl MomentumManager {
    /// The wheel assist's budget from the duration τ of this detumbling [N m s]:
    /// `detumble_wheel_h_max` · clamp((τ − t₀)/(t₁ − t₀), 0, 1) with (t₀, t₁) = `detumble_assist_t`.
    /// A detumbling that lasts is slow because the field lies along the momentum left (the B-dot
    /// then removes it at a fraction of its authority, for thousands of seconds): the wheel takes
    /// that momentum, the body slows, POINTING starts (star tracker, slew) and its dump removes the
    /// momentum later, with the same magnetic authority, once the field has turned.
    pub fn late_assist_budget(&self, p: &GncParams, t: f64) -> f64 {
        p.detumble_wheel_h_max_nms * ramp_fraction(t - self.detumble_start_s, p.detumble_assist_t_s)
    }

    /// The wheel assist's budget in DETUMBLE at time t [N m s]: the one fixed at the first
    /// converged rate estimate (`converged`), or the one a long detumbling has grown to (logged
    /// once when it starts growing).
    pub fn detumble_budget(&mut self, t: f64, converged: bool, e: &Estimate, events: &mut Vec<String>) -> f64 {
        if converged && self.assist_budget_nms.is_none() {
            self.assist_budget_nms = Some(e.wheel_assist_budget());
        }
        let p = e.params;
        let late = self.late_assist_budget(p, t);
        if late > 0.0 && !self.late_assist_reported {
            self.late_assist_reported = true;
            let [t0, t1] = p.detumble_assist_t_s;
            events.push(format!(
                "t = {t:.3} s: DETUMBLE for {:.1} s > detumble_assist_t[1] = {t0:.1} s: the wheel assist's budget grows \
                 to detumble_wheel_h_max = {:.3} N m s at {t1:.1} s of detumbling (the system momentum gave {:.3} N m s)",
                t - self.detumble_start_s,
                p.detumble_wheel_h_max_nms,
                self.assist_budget_nms.unwrap_or(0.0)
            ));
        }
        self.assist_budget_nms.unwrap_or(0.0).max(late)
    }

    /// The momentum of body + wheel that POINTING has to dump (body axes) [N m s], and the
    /// wheel momentum it keeps [N m s]. ΔH = Jω_est + (h_rw − unload_h_target)ẑ; at the target,
    /// at rest, the wheel holds the component of ΔH along the target's Z axis ẑ_T, so only the
    /// rest must leave through the magnetorquers. The wheel keeps k = f·clamp(ΔH·ẑ_T,
    /// ±detumble_wheel_h_max) with f = clamp(5 ẑ_B·ẑ_T, 0, 1): only when the body's Z axis is in
    /// the target's hemisphere (a body at rest holds ΔH along its own Z, so the dump then turns
    /// it towards +ẑ_T, not −ẑ_T). Returns (ΔH − k ẑ_T, k (ẑ_T)_z).
    pub fn momentum_to_dump(&self, e: &Estimate) -> (Vector3<f64>, f64) {
        let dh = e.momentum_error_b();
        if !e.mekf.initialised {
            return (dh, 0.0);
        }
        let z_t = e.target_z_b();
        let keep = self.kept_nms.unwrap_or_else(|| e.momentum_to_keep());
        (dh - keep * z_t, keep * z_t.z)
    }

    /// The dump ends below pointing_unload_h / (1 + |k|/0.5 N m s): the residual ⟂ ẑ_T tilts the
    /// wheel axis, held by k, by atan(residual/|k|), which the slew could only remove as slowly as
    /// the dump itself (0.3 N m s against k = 2 N m s: 8.5°; 0.06 N m s: 1.7°).
    pub fn dump_threshold_nms(&self, p: &GncParams) -> f64 {
        let k = self.kept_nms.unwrap_or(0.0);
        p.pointing_unload_h_nms / (1.0 + k.abs() / 0.5)
    }

    /// After a mode switch to `mode` at time t: no dump, nothing kept; a new DETUMBLE restarts
    /// the clock of the late budget; a new POINTING decides what the wheel keeps and whether
    /// the momentum must be dumped before the slew (logged).
    pub fn mode_switched(&mut self, t: f64, mode: Mode, e: &Estimate, events: &mut Vec<String>) {
        self.dump_active = false;
        self.kept_nms = None;
        if mode == Mode::Detumble {
            self.detumble_start_s = t;
            self.late_assist_reported = false;
        }
        if mode == Mode::Pointing {
            let p = e.params;
            // what the wheel keeps is decided now, once (a wheel momentum that followed ΔH
            // would justify whatever the allocation piled into it)
            self.kept_nms = Some(e.momentum_to_keep());
            // the wheel's momentum beyond what it may keep at the target decides
            let (dump_b, kept_z) = self.momentum_to_dump(e);
            let dh_w = e.wheel_excess_nms(kept_z).abs();
            if dh_w > p.pointing_unload_h_nms && p.pointing_unload_h_nms < p.rw_h_max_nms {
                self.dump_active = true;
                self.dump_start_s = t;
                events.push(format!(
                    "t = {t:.3} s: POINTING: wheel momentum to dump |h_rw - unload_h_target - kept| = {dh_w:.3} N m s > pointing_unload_h \
                     {:.3} N m s (h_rw = {:.3} N m s, kept along the target's Z {:.3} N m s): dumping the momentum of body + wheel \
                     ({:.3} N m s) before the slew",
                    p.pointing_unload_h_nms,
                    e.h_rw_nms,
                    kept_z,
                    dump_b.norm()
                ));
            }
        }
    }

    /// In POINTING at time t: a dump in progress ends once the momentum is below
    /// [`Self::dump_threshold_nms`] (an event), or after `DUMP_MAX_ORBITS` orbits (a warning).
    pub fn update_dump(&mut self, t: f64, e: &Estimate, events: &mut Vec<String>, warnings: &mut Vec<String>) {
        if !self.dump_active {
            return;
        }
        let p = e.params;
        let dh = self.momentum_to_dump(e).0.norm();
        let done = self.dump_threshold_nms(p);
        let limit_s = DUMP_MAX_ORBITS * bdot::orbit_period_s(p.orbit_a_m);
        if dh <= done {
            self.dump_active = false;
            events.push(format!(
                "t = {t:.3} s: POINTING: momentum of body + wheel {dh:.3} N m s (h_rw = {:.3} N m s) <= pointing_unload_h \
                 / (1 + |kept| / 0.5 N m s) = {:.3} N m s after {:.1} s of dumping: slew starts",
                e.h_rw_nms,
                done,
                t - self.dump_start_s
            ));
        } else if t - self.dump_start_s >= limit_s {
            self.dump_active = false;
            warnings.push(format!(
                "t = {t:.3} s: POINTING: momentum dump stopped after {:.1} s ({DUMP_MAX_ORBITS} orbits) with {dh:.3} N m s \
                 left (> pointing_unload_h {:.3} N m s; the field geometry does not allow more): slew starts anyway",
                t - self.dump_start_s,
                p.pointing_unload_h_nms
            ));
        }
    }

    /// The slew's hysteresis at the attitude error `err` [rad]: it runs from above `slew_angle`
    /// until below `SLEW_EXIT_FRACTION` of it (both logged); when it ends, what the wheel keeps
    /// is re-decided. Returns whether POINTING is slewing.
    pub fn update_slew(&mut self, t: f64, err: f64, e: &Estimate, events: &mut Vec<String>) -> bool {
        let p = e.params;
        let slewing = if self.slewing { err > SLEW_EXIT_FRACTION * p.slew_angle_rad } else { err > p.slew_angle_rad };
        if slewing != self.slewing {
            events.push(if slewing {
                format!(
                    "t = {t:.3} s: POINTING: slew starts, attitude error {:.3} deg > slew_angle {:.3} deg",
                    err.to_degrees(),
                    p.slew_angle_rad.to_degrees()
                )
            } else {
                format!(
                    "t = {t:.3} s: POINTING: slew ends, attitude error {:.3} deg < slew_angle · {SLEW_EXIT_FRACTION} = {:.3} deg",
                    err.to_degrees(),
                    SLEW_EXIT_FRACTION * p.slew_angle_rad.to_degrees()
                )
            });
            self.slewing = slewing;
            if !slewing {
                // near the target the wheel's momentum lies along ẑ_T: keep what it
                // holds rather than unload it against the attitude (see `kept_nms`)
                self.kept_nms = Some(e.momentum_to_keep());
            }
        }
        slewing
    }

    /// The wheel's excess momentum to unload in POINTING ([`Estimate::wheel_excess_nms`] of
    /// what it keeps) [N m s] and the allocation's weight μ of the unloading wish. During the
    /// slew μ grows steeply with the excess (x = Δh / pointing_unload_h): 2× at x = 1, 17× at
    /// 2, so that the along-b̂ torque the wheel makes cannot pile up momentum that would stiffen
    /// the body against the slew.
    pub fn unloading(&self, slewing: bool, e: &Estimate) -> (f64, f64) {
        let p = e.params;
        let excess = e.wheel_excess_nms(self.momentum_to_dump(e).1);
        let mu = if slewing {
            let x = excess / p.pointing_unload_h_nms;
            p.alloc_slew_weight * (1.0 + x.powi(4))
        } else {
            p.alloc_wheel_weight
        };
        (excess, mu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use adcs_core::quaternion::Quat;

    /// An initialised MEKF at rest at the attitude `q`.
    fn mekf_at(q: Quat) -> Mekf {
        Mekf { initialised: true, q_bn: q, omega_bn_b: Vector3::zeros(), ..Default::default() }
    }

    /// Truth: what the wheel keeps is the value frozen at the handover, not the present ΔH·ẑ_T
    /// (frozen 0 → the whole ΔH is to dump even at the target); the dump ends below
    /// 0.3/(1 + |k|/0.5): 0.06 N m s for k = 2, 0.3 for k = 0. Exact.
    #[test]
    fn kept_momentum_is_frozen_and_sets_the_dump_threshold() {
        let (p, mekf) = (GncParams::default(), mekf_at(Quat::identity()));
        let e = Estimate::new(&p, &mekf, 2.0);
        let mut mm = MomentumManager { kept_nms: Some(0.0), ..Default::default() };
        let (dump, keep) = mm.momentum_to_dump(&e);
        assert_eq!((dump, keep), (Vector3::new(0.0, 0.0, 2.0), 0.0));
        assert_eq!(mm.dump_threshold_nms(&p), 0.3);
        mm.kept_nms = Some(2.0);
        assert!((mm.dump_threshold_nms(&p) - 0.06).abs() < 1e-15);
        assert!(mm.momentum_to_dump(&e).0.norm() < 1e-12);
    }

    /// Truth: the budget rule b·clamp((H − H₀)/(H₁ − H₀), 0, 1) with b = 2.5, (H₀, H₁) = (5, 7.5)
    /// N m s, by hand: H = 4 N m s (below H₀) → 0; H = 6.25 → 1.25 (half); H = 9.6 (the nominal
    /// tip-off) → 2.5. Exact.
    #[test]
    fn wheel_assist_budget_grows_with_the_momentum() {
        let p = GncParams {
            detumble_wheel_h_max_nms: 2.5, // the rule, whatever the defaults
            detumble_assist_h_nms: [5.0, 7.5],
            ..Default::default()
        };
        let mut mekf = mekf_at(Quat::identity());
        let jz = p.inertia_b_kg_m2[(2, 2)];
        for (h, want) in [(4.0, 0.0), (6.25, 1.25), (9.6, 2.5)] {
            mekf.omega_bn_b = Vector3::new(0.0, 0.0, h / jz);
            let got = Estimate::new(&p, &mekf, 0.0).wheel_assist_budget();
            assert!((got - want).abs() < 1e-12, "H = {h}: {got}");
        }
    }

    /// Truth: at rest at the target (A_BN = A_target = I) the wheel's momentum is along ẑ_T, so
    /// it is kept (up to detumble_wheel_h_max = 2.5 N m s) and nothing is to dump; with the body
    /// upside down (ẑ_B·ẑ_T = −1) nothing is kept. Always dump + keep·ẑ_T = ΔH (1e-12).
    #[test]
    fn momentum_to_dump_keeps_what_the_wheel_holds_at_the_target() {
        let mm = MomentumManager::default();
        let p = GncParams::default();
        let at_target = mekf_at(Quat::identity());
        let (dump, keep) = mm.momentum_to_dump(&Estimate::new(&p, &at_target, 2.0));
        assert!(dump.norm() < 1e-12 && (keep - 2.0).abs() < 1e-12, "{dump:?} {keep}");
        let p25 = GncParams { detumble_wheel_h_max_nms: 2.5, ..Default::default() }; // the clamp, whatever the default
        let (dump, keep) = mm.momentum_to_dump(&Estimate::new(&p25, &at_target, -3.0));
        assert!((dump - Vector3::new(0.0, 0.0, -0.5)).norm() < 1e-12 && (keep + 2.5).abs() < 1e-12);
        // 180° about X: ẑ_B = −ẑ_T
        let upside_down = mekf_at(Quat(nalgebra::Vector4::new(1.0, 0.0, 0.0, 0.0)));
        let (dump, keep) = mm.momentum_to_dump(&Estimate::new(&p, &upside_down, 2.0));
        assert!((dump - Vector3::new(0.0, 0.0, 2.0)).norm() < 1e-12 && keep == 0.0);
        // 60° about X, body rate: part kept along ẑ_T, the sum is ΔH
        let half = 30f64.to_radians();
        let mut tilted = mekf_at(Quat(nalgebra::Vector4::new(half.sin(), 0.0, 0.0, half.cos())));
        tilted.omega_bn_b = Vector3::new(1e-3, -2e-3, 5e-4);
        let (dump, keep) = mm.momentum_to_dump(&Estimate::new(&p, &tilted, 1.0));
        let dh = p.inertia_b_kg_m2 * tilted.omega_bn_b + Vector3::new(0.0, 0.0, 1.0);
        let z_t = tilted.a_bn() * Vector3::z();
        assert!(keep.abs() > 0.1);
        assert!((dump + keep / z_t.z * z_t - dh).norm() < 1e-12);
        assert!(dump.dot(&z_t).abs() < 1e-12);
    }
}
