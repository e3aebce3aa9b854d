//! Earth's magnetic field as a centred dipole (MISSION.md, "Physics and conventions").
//!
//! `B(r) = (R_ref/|r|)³ [3 (m̂·r̂) r̂ − m̂] B₀` with `m̂ = (g11, h11, g10)/B₀` fixed to the rotating
//! Earth (tilted model), or `m̂ = −Z_N` not rotating (aligned model, for validation).
//! **Limits:** degree 1 only; no secular variation, no crustal or external fields.

use crate::constants::{IGRF13_G10_NT, IGRF13_G11_NT, IGRF13_H11_NT, NT, OMEGA_EARTH_RAD_S, R_FIELD_REF_M};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Which dipole.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FieldModel {
    /// Dipole along −Z_N, fixed in inertial space.
    Aligned,
    /// IGRF degree-1 dipole fixed to the Earth, which rotates at `OMEGA_EARTH_RAD_S`.
    Tilted,
}

/// Which field model a unit flies or carries (`field_model` of the plant and of the GNC): one
/// of the dipoles of [`FieldModel`], or IGRF-14 ([`crate::igrf`]) at the epoch's date, fixed to
/// the Earth. The plant and the GNC share the type (and its codes 0, 1, 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FieldChoice {
    /// 0: dipole along −Z_N, not rotating.
    Aligned,
    /// 1: the tilted dipole of the degree-1 coefficients, fixed to the Earth.
    Tilted,
    /// 2: IGRF-14 to a degree (1…13) at the epoch's date, fixed to the Earth.
    Igrf,
}

impl FieldChoice {
    /// The dipole of codes 0 and 1; `None` for IGRF.
    pub fn dipole(self) -> Option<FieldModel> {
        match self {
            FieldChoice::Aligned => Some(FieldModel::Aligned),
            FieldChoice::Tilted => Some(FieldModel::Tilted),
            FieldChoice::Igrf => None,
        }
    }
}

/// A centred dipole field model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DipoleField {
    pub model: FieldModel,
    /// `B₀ = √(g10² + g11² + h11²)` [T].
    b0_t: f64,
    /// Unit dipole axis in the Earth-fixed frame.
    m_hat_e: Vector3<f64>,
}

impl DipoleField {
    /// The field of MISSION.md: IGRF-13 (2020) degree-1 coefficients g10, g11, h11.
    pub fn igrf13_2020(model: FieldModel) -> Self {
        DipoleField::new(model, IGRF13_G10_NT, IGRF13_G11_NT, IGRF13_H11_NT)
            .expect("the IGRF-13 coefficients are not all zero")
    }

    /// Field from the degree-1 Gauss coefficients [nT]. Returns `None` when all are zero.
    pub fn new(model: FieldModel, g10_nt: f64, g11_nt: f64, h11_nt: f64) -> Option<Self> {
        let m = Vector3::new(g11_nt, h11_nt, g10_nt);
        let b0_nt = m.norm();
        if !(b0_nt > 0.0 && b0_nt.is_finite()) {
            return None;
        }
        let m_hat_e = match model {
            FieldModel::Aligned => Vector3::new(0.0, 0.0, -1.0),
            FieldModel::Tilted => m / b0_nt,
        };
        Some(DipoleField { model, b0_t: b0_nt * NT, m_hat_e })
    }

    /// Field strength scale `B₀` [T].
    pub fn b0_t(&self) -> f64 {
        self.b0_t
    }

    /// Unit dipole axis in N at time `t_s` since epoch.
    pub fn m_hat_n(&self, t_s: f64) -> Vector3<f64> {
        match self.model {
            FieldModel::Aligned => self.m_hat_e,
            FieldModel::Tilted => {
                let (s, c) = (OMEGA_EARTH_RAD_S * t_s).sin_cos();
                let m = &self.m_hat_e;
                Vector3::new(c * m.x - s * m.y, s * m.x + c * m.y, m.z)
            }
        }
    }

    /// Field at position `r_e_m` in the Earth-fixed frame E, E components [T]: the dipole of
    /// `m_hat_e` (for the tilted model; the aligned one is not Earth-fixed). The plant uses it
    /// with the IERS Earth, which turns E otherwise than the seed's uniform rotation.
    pub fn b_earth_fixed(&self, r_e_m: &Vector3<f64>) -> Vector3<f64> {
        let r = r_e_m.norm();
        let r_hat = r_e_m / r;
        let m_hat = &self.m_hat_e;
        let scale = (R_FIELD_REF_M / r).powi(3) * self.b0_t;
        (3.0 * m_hat.dot(&r_hat) * r_hat - m_hat) * scale
    }

    /// Field at position `r_n_m` (inertial, m) and time `t_s`, inertial components [T].
    pub fn b_n(&self, r_n_m: &Vector3<f64>, t_s: f64) -> Vector3<f64> {
        let r = r_n_m.norm();
        let r_hat = r_n_m / r;
        let m_hat = self.m_hat_n(t_s);
        let scale = (R_FIELD_REF_M / r).powi(3) * self.b0_t;
        (3.0 * m_hat.dot(&r_hat) * r_hat - m_hat) * scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: on the dipole axis B = 2 B₀ (R/r)³ along the axis direction; on the magnetic
    /// equator B = −B₀ (R/r)³ m̂ (textbook dipole, e.g. Wertz, Spacecraft Attitude Determination, §H).
    #[test]
    fn aligned_dipole_pole_and_equator() {
        let f = DipoleField::igrf13_2020(FieldModel::Aligned);
        let r = 7000e3;
        let k = (R_FIELD_REF_M / r).powi(3) * f.b0_t();
        let pole = f.b_n(&Vector3::new(0.0, 0.0, r), 123.0);
        assert!((pole - Vector3::new(0.0, 0.0, -2.0 * k)).norm() < 1e-18);
        let eq = f.b_n(&Vector3::new(r, 0.0, 0.0), 0.0);
        assert!((eq - Vector3::new(0.0, 0.0, k)).norm() < 1e-18);
    }

    /// Truth: the tilted axis rotates with the Earth — after a sidereal day it is back.
    #[test]
    fn tilted_dipole_rotates_with_earth() {
        let f = DipoleField::igrf13_2020(FieldModel::Tilted);
        let day = 2.0 * std::f64::consts::PI / OMEGA_EARTH_RAD_S;
        assert!((f.m_hat_n(0.0) - f.m_hat_n(day)).norm() < 1e-12);
        assert!((f.m_hat_n(0.0) - f.m_hat_n(day / 2.0)).norm() > 0.1);
        assert!(DipoleField::new(FieldModel::Tilted, 0.0, 0.0, 0.0).is_none());
    }
}
