//! The command held over the next interval, one function per mode: the B-dot and the wheel
//! assist in DETUMBLE; in POINTING the momentum dump before the slew, then the PD with its
//! allocation (slew and fine pointing), from the phase `momentum` keeps.

use crate::momentum::Estimate;
use crate::pointing::{self, ActuatorLimits};
use crate::{bdot, Gnc, Mode, MAG_MAX_AGE_S};
use nalgebra::Vector3;

/// A command and the torque demand it meets.
struct Command {
    m_cmd_b_am2: Vector3<f64>,
    rw_torque_cmd_nm: f64,
    /// The demand on the actuators in POINTING (`GncOutputs::tau_demand_b_nm`), zero in DETUMBLE [N m].
    tau_demand_b_nm: Vector3<f64>,
}

impl Command {
    /// No dipole, no wheel torque, no demand.
    fn idle() -> Command {
        Command { m_cmd_b_am2: Vector3::zeros(), rw_torque_cmd_nm: 0.0, tau_demand_b_nm: Vector3::zeros() }
    }
}

impl Gnc {
    /// Computes the command of the present mode (and POINTING phase) at time t and holds it,
    /// with the field the MEKF will use for its magnetic torque.
    pub(crate) fn command(&mut self, t: f64) {
        let field = if self.mag_ok && t - self.mag_t_last_s <= MAG_MAX_AGE_S { Some(self.mag_b_last_t) } else { None };
        let lim = ActuatorLimits {
            mtq_max_am2: self.params.mtq_max_am2,
            rw_torque_max_nm: self.params.rw_torque_max_nm,
            rw_h_max_nms: self.params.rw_h_max_nms,
        };
        let c = match self.modes.mode {
            Mode::Detumble => self.command_detumble(t, field, &lim),
            Mode::Pointing if !self.mekf.initialised => Command::idle(),
            Mode::Pointing if self.momentum.dump_active => self.command_dump(field, &lim),
            Mode::Pointing => self.command_pointing(t, field, &lim),
        };
        self.m_cmd_b_am2 = c.m_cmd_b_am2;
        self.rw_torque_cmd_nm = c.rw_torque_cmd_nm;
        self.outputs.tau_demand_b_nm = c.tau_demand_b_nm;
        self.b_n_hold_t = match (field, self.mekf.initialised) {
            (Some(b), true) => self.mekf.a_bn().transpose() * b,
            _ => Vector3::zeros(),
        };
    }

    /// DETUMBLE: the B-dot dipole (the rate form once the MEKF rate has converged) and the wheel
    /// assist within the budget of `momentum`.
    fn command_detumble(&mut self, t: f64, field: Option<Vector3<f64>>, lim: &ActuatorLimits) -> Command {
        // wheel assist and the rate form of the B-dot: only on a converged rate
        // estimate (measurements only)
        let converged = self.mekf.initialised && self.mekf.rate_3sigma_rad_s() < self.params.mekf_converged_rate_rad_s;
        let m = match field {
            Some(b) => {
                let bhat_dot = if converged && self.params.bdot_rate_estimate {
                    // the rate weighted by the inertia, Jω/J_min: the torque then opposes
                    // the body's momentum ⟂ b (cross-product law), with the same gain
                    let w_h = self.params.inertia_b_kg_m2 * self.mekf.omega_bn_b / self.j_min_kg_m2;
                    bdot::bhat_rate_from_omega(&b, &w_h)
                } else {
                    self.deriv.y
                };
                bdot::bdot_dipole(self.bdot_gain_nms, &b, &bhat_dot, lim.mtq_max_am2)
            }
            None => Vector3::zeros(),
        };
        let e = Estimate::new(&self.params, &self.mekf, self.h_rw_nms);
        let budget = self.momentum.detumble_budget(t, converged, &e, &mut self.events);
        let p = &self.params;
        let rw = if p.detumble_wheel_gain_nms > 0.0 && converged && budget > 0.0 {
            bdot::wheel_assist_torque(
                p.detumble_wheel_gain_nms,
                self.mekf.omega_bn_b.z,
                self.h_rw_nms,
                lim.rw_torque_max_nm,
                budget.min(lim.rw_h_max_nms),
            )
        } else {
            0.0
        };
        Command { m_cmd_b_am2: m, rw_torque_cmd_nm: rw, tau_demand_b_nm: Vector3::zeros() }
    }

    /// POINTING, dumping the momentum before the slew (no attitude control).
    fn command_dump(&self, field: Option<Vector3<f64>>, lim: &ActuatorLimits) -> Command {
        let p = &self.params;
        let e = Estimate::new(p, &self.mekf, self.h_rw_nms);
        let a = pointing::dump_momentum_vector(
            &self.momentum.momentum_to_dump(&e).0,
            self.mekf.omega_bn_b.z,
            self.h_rw_nms,
            p.unload_gain_1_s,
            p.kd.z,
            field.as_ref(),
            lim,
        );
        Command {
            m_cmd_b_am2: a.m_cmd_b_am2,
            rw_torque_cmd_nm: a.rw_torque_cmd_nm,
            // the demand the actuators meet: the magnetic torque, and −k_z ω_z about Z
            tau_demand_b_nm: Vector3::new(a.tau_mtq_b_nm.x, a.tau_mtq_b_nm.y, -p.kd.z * self.mekf.omega_bn_b.z),
        }
    }

    /// POINTING after the dump, slewing or fine pointing: PD with the braking and gyroscopic
    /// rate limits, the feed-forwards, and the allocation with the unloading of what the wheel
    /// need not keep (weighted more during the slew).
    fn command_pointing(&mut self, t: f64, field: Option<Vector3<f64>>, lim: &ActuatorLimits) -> Command {
        let p = &self.params;
        let e = Estimate::new(p, &self.mekf, self.h_rw_nms);
        let a_est = self.mekf.a_bn();
        let theta = pointing::attitude_error(&a_est, &p.a_target_bn);
        let slewing = self.momentum.update_slew(t, theta.norm(), &e, &mut self.events);
        let (excess, mu) = self.momentum.unloading(slewing, &e);
        let rate_limit =
            pointing::gyroscopic_rate_limit(&p.pointing_rate_limit_rad_s, self.h_rw_nms, p.slew_gyro_torque_nm);
        let mut tau =
            pointing::pd_torque_braking(&theta, &self.mekf.omega_bn_b, &p.kp, &p.kd, &rate_limit, &p.slew_accel_rad_s2);
        if p.ff_gravity_gradient && self.r_n_valid {
            tau -= pointing::gravity_gradient_torque(&a_est, &self.r_n_m, &p.inertia_b_kg_m2);
        }
        if p.ff_gyroscopic {
            let w = &self.mekf.omega_bn_b;
            tau += w.cross(&(p.inertia_b_kg_m2 * w + self.h_rw_nms * Vector3::z()));
        }
        // unloading of what the wheel need not keep (see `MomentumManager::momentum_to_dump`)
        let tau_u = p.unload_gain_1_s * excess;
        let a = pointing::allocate(&tau, tau_u, mu, field.as_ref(), self.h_rw_nms, lim);
        Command { m_cmd_b_am2: a.m_cmd_b_am2, rw_torque_cmd_nm: a.rw_torque_cmd_nm, tau_demand_b_nm: tau }
    }
}

#[cfg(test)]
mod tests {
    use crate::{bdot, Gnc, GncParams, Mode};
    use adcs_core::quaternion::Quat;
    use nalgebra::Vector3;

    fn gnc_at(q: Quat, h_rw: f64) -> Gnc {
        let mut g = Gnc::new(GncParams::default()).unwrap();
        g.mekf.initialised = true;
        g.mekf.q_bn = q;
        g.mekf.omega_bn_b = Vector3::zeros();
        g.h_rw_nms = h_rw;
        g
    }

    /// Truth: the rate form of the B-dot by hand — with a converged MEKF (P = 0 here) the dipole
    /// is `bdot_dipole(k, b, b̂ × Jω/J_min)` exactly, its torque opposes the body's momentum
    /// ((m × b)·Jω < 0), and with `bdot_rate_estimate` = false it is the filtered derivative's
    /// (zero after a reset on a still field).
    #[test]
    fn rate_form_bdot_opposes_the_body_momentum() {
        let b = Vector3::new(2e-5, -1.5e-5, 3e-5);
        for rate_form in [true, false] {
            let mut g = gnc_at(Quat::identity(), 0.0);
            g.params.bdot_rate_estimate = rate_form;
            g.params.detumble_wheel_gain_nms = 0.0;
            g.mekf.omega_bn_b = Vector3::new(0.004, -0.003, 0.002);
            g.mekf.p = nalgebra::Matrix6::zeros(); // converged
            (g.mag_ok, g.mag_b_last_t, g.mag_t_last_s) = (true, b, 100.0);
            g.deriv.reset(&b.normalize());
            g.command(100.0);
            let jw = g.params.inertia_b_kg_m2 * g.mekf.omega_bn_b;
            if rate_form {
                let want = bdot::bdot_dipole(g.bdot_gain_nms, &b, &b.normalize().cross(&(jw / 62.45)), 30.0);
                assert_eq!(g.m_cmd_b_am2, want);
                assert!(g.m_cmd_b_am2.cross(&b).dot(&jw) < 0.0);
            } else {
                assert_eq!(g.m_cmd_b_am2, Vector3::zeros());
            }
        }
    }

    /// Truth: the slew's hysteresis [slew_angle/2, slew_angle] = [5°, 10°] by hand, and what the
    /// wheel keeps re-decided when the slew ends: 6° about X (above 5°) stays in the slew with
    /// the handover's k = 0; 4° leaves it and keeps the wheel's 1 N m s, which lies along ẑ_T
    /// within cos 4°: k = ΔH·ẑ_T = 1·cos 4° (f = 1), exact to 1e-12.
    #[test]
    fn slew_ends_below_half_the_slew_angle_and_keeps_the_wheel_momentum() {
        let rot_x = |deg: f64| {
            let half = (deg.to_radians()) / 2.0;
            Quat(nalgebra::Vector4::new(half.sin(), 0.0, 0.0, half.cos()))
        };
        for (deg, still_slewing) in [(6.0, true), (4.0, false)] {
            let mut g = gnc_at(rot_x(deg), 1.0);
            g.modes.mode = Mode::Pointing;
            g.momentum.slewing = true;
            g.momentum.kept_nms = Some(0.0);
            g.command(100.0);
            assert_eq!(g.momentum.slewing, still_slewing, "{deg} deg");
            let want = if still_slewing { 0.0 } else { deg.to_radians().cos() };
            let kept = g.momentum.kept_nms;
            assert!((kept.unwrap() - want).abs() < 1e-12, "{deg} deg: {kept:?}");
        }
    }
}
