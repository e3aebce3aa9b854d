//! Actuator physics: magnetorquer saturation and the reaction wheel's torque and momentum limits.
//!
//! **Limits:** ideal actuators otherwise: no magnetorquer time constant or hysteresis, no wheel
//! friction, motor dynamics, jitter or tachometer error.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The magnetorquer dipole actually produced: each axis clamped to ±`mtq_max_am2` [A m²].
/// A non-finite command component produces no dipole (the glue is expected to refuse it first,
/// see `PlantCommand::check`); this keeps a NaN from entering the state.
#[inline]
pub fn saturate_dipole_b_am2(m_cmd_b_am2: &Vector3<f64>, mtq_max_am2: f64) -> Vector3<f64> {
    m_cmd_b_am2.map(|m| if m.is_finite() { m.clamp(-mtq_max_am2, mtq_max_am2) } else { 0.0 })
}

/// The wheel's limits: torque and momentum (the momentum limit is
/// min(rw_h_max, rw_inertia · rw_speed_max), the speed being relative to the body).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WheelLimits {
    pub torque_max_nm: f64,
    pub h_limit_nms: f64,
}

impl WheelLimits {
    /// ḣ_w actually applied for command `cmd_nm` with the wheel at `h_w_nms`: the command
    /// clamped to ±torque_max, and zero when the wheel is at its momentum limit and the command
    /// pushes it further. A command that pulls the wheel back from the limit is applied.
    #[inline]
    pub fn applied_torque_nm(&self, cmd_nm: f64, h_w_nms: f64) -> f64 {
        if !cmd_nm.is_finite() {
            return 0.0;
        }
        let tau = cmd_nm.clamp(-self.torque_max_nm, self.torque_max_nm);
        let at_limit = h_w_nms.abs() >= self.h_limit_nms;
        if at_limit && tau * h_w_nms > 0.0 {
            0.0
        } else {
            tau
        }
    }

    /// If the wheel, starting at `h_w_nms` under constant `torque_nm`, reaches its momentum
    /// limit within `dt_s`, the time it takes and the limit reached (±h_limit).
    #[inline]
    pub fn time_to_limit_s(&self, torque_nm: f64, h_w_nms: f64, dt_s: f64) -> Option<(f64, f64)> {
        if torque_nm == 0.0 {
            return None;
        }
        let target = self.h_limit_nms.copysign(torque_nm);
        let t_hit = (target - h_w_nms) / torque_nm;
        if t_hit < dt_s {
            Some((t_hit.max(0.0), target))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: the ZARM MT30-2 limit of ±30 A m² per axis (MISSION.md), applied axis by axis.
    #[test]
    fn magnetorquer_saturates_per_axis() {
        let m = saturate_dipole_b_am2(&Vector3::new(45.0, -12.0, -31.0), 30.0);
        assert_eq!(m, Vector3::new(30.0, -12.0, -30.0));
        let m = saturate_dipole_b_am2(&Vector3::new(f64::NAN, f64::INFINITY, 1.0), 30.0);
        assert_eq!(m, Vector3::new(0.0, 0.0, 1.0));
    }

    /// Truth: the wheel rules of MISSION.md: clamp to ±26.5 mN m, zero beyond the momentum
    /// limit in the direction that would exceed it.
    #[test]
    fn wheel_torque_rules() {
        let w = WheelLimits { torque_max_nm: 26.5e-3, h_limit_nms: 18.0 };
        assert_eq!(w.applied_torque_nm(1.0, 0.0), 26.5e-3);
        assert_eq!(w.applied_torque_nm(-1.0, 0.0), -26.5e-3);
        assert_eq!(w.applied_torque_nm(0.01, 5.0), 0.01);
        assert_eq!(w.applied_torque_nm(0.01, 18.0), 0.0);
        assert_eq!(w.applied_torque_nm(-0.01, 18.0), -0.01, "unloading from the limit is allowed");
        assert_eq!(w.applied_torque_nm(-0.01, -18.0), 0.0);
        assert_eq!(w.applied_torque_nm(0.01, -18.0), 0.01);
        assert_eq!(w.applied_torque_nm(f64::NAN, 0.0), 0.0);
        let (t_hit, limit) = w.time_to_limit_s(0.02, 17.9, 10.0).unwrap();
        assert!((t_hit - 5.0).abs() < 1e-12 && limit == 18.0);
        assert_eq!(w.time_to_limit_s(0.02, 17.9, 1.0), None);
        assert_eq!(w.time_to_limit_s(-0.02, 17.9, 10.0), None);
        assert_eq!(w.time_to_limit_s(0.0, 17.9, 10.0), None);
    }
}
