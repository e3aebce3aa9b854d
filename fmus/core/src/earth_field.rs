//! The geomagnetic field of a model in inertial axes (issue 16): a dipole or IGRF-14 fixed to the
//! seed's or the IERS Earth. The plant's truth (before the unmodelled field) and the GNC's onboard
//! model are both this type, so that they are the same code:
//!
//! - a dipole with the seed's Earth: `DipoleField::b_n(r, t)` (the seed's code, bit for bit);
//! - the aligned dipole with the IERS Earth: the same (it is not Earth-fixed);
//! - the tilted dipole with the IERS Earth: `A_ENᵀ · b_E(A_EN r)`, the dipole fixed to the
//!   IERS Earth (`DipoleField::b_earth_fixed`);
//! - IGRF-14 (either Earth): `A_ENᵀ · IGRF(A_EN r)`, the coefficients at the epoch's date (held
//!   over the run).
//!
//! The B-dot sizing formula needs a dipole ([`EarthField::sizing_dipole`]): the dipole itself,
//! or with IGRF the tilted dipole of IGRF's own degree-1 coefficients g10, g11, h11 at the
//! epoch's date (only its tilt enters the formula, which the Earth orientation does not change).

use crate::earth::{EarthModel, EarthOrientation, EarthOrientationCache};
use crate::field::{DipoleField, FieldModel};
use crate::igrf::Igrf;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The field's model, before the Earth orientation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum FieldSource {
    Dipole(DipoleField),
    /// IGRF-14 at the epoch's date.
    Igrf(Box<Igrf>),
}

/// A field model with its Earth: the model, the Earth orientation and the Earth orientation's
/// interpolation cache (not part of the state, ignored by `==`: it never changes a result).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EarthField {
    model: FieldSource,
    earth: EarthOrientation,
    #[serde(skip)]
    cache: EarthOrientationCache,
}

impl PartialEq for EarthField {
    fn eq(&self, other: &Self) -> bool {
        self.model == other.model && self.earth == other.earth
    }
}

impl EarthField {
    pub fn new(model: FieldSource, earth: EarthOrientation) -> Self {
        EarthField { model, earth, cache: EarthOrientationCache::default() }
    }

    pub fn model(&self) -> &FieldSource {
        &self.model
    }

    pub fn earth(&self) -> &EarthOrientation {
        &self.earth
    }

    /// The field at `r_n_m` (inertial, m) at `t_s` since the epoch, inertial components [T].
    pub fn b_n(&mut self, r_n_m: &Vector3<f64>, t_s: f64) -> Vector3<f64> {
        match (&self.model, self.earth.model()) {
            (FieldSource::Dipole(d), EarthModel::Seed) => d.b_n(r_n_m, t_s),
            (FieldSource::Dipole(d), EarthModel::Iers) if d.model == FieldModel::Aligned => d.b_n(r_n_m, t_s),
            (FieldSource::Dipole(d), EarthModel::Iers) => {
                let a_en = self.earth.a_en(t_s, &mut self.cache);
                a_en.transpose() * d.b_earth_fixed(&(a_en * r_n_m))
            }
            (FieldSource::Igrf(igrf), _) => {
                let a_en = self.earth.a_en(t_s, &mut self.cache);
                a_en.transpose() * igrf.field_itrf_t(&(a_en * r_n_m))
            }
        }
    }

    /// The dipole of the B-dot sizing formula: the dipole model itself, or with IGRF the tilted
    /// dipole of its g10, g11, h11 at the epoch's date (`None` only if those are all zero).
    pub fn sizing_dipole(&self) -> Option<DipoleField> {
        match &self.model {
            FieldSource::Dipole(d) => Some(*d),
            FieldSource::Igrf(igrf) => {
                DipoleField::new(FieldModel::Tilted, igrf.g_nt(1, 0), igrf.g_nt(1, 1), igrf.h_nt(1, 1))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time::Epoch;

    fn positions() -> Vec<(Vector3<f64>, f64)> {
        (0..40)
            .map(|k| {
                let a = 0.37 * k as f64;
                let r = Vector3::new(a.cos() * 0.8, a.sin() * 0.6, (0.7 * a).sin() * 0.5).normalize() * 6878e3;
                (r, 431.7 * k as f64)
            })
            .collect()
    }

    fn earth(model: EarthModel) -> EarthOrientation {
        EarthOrientation::new(model, Epoch::default(), 0.0, 0.0, 0.0).unwrap()
    }

    /// Truth: the seed's onboard model (`DipoleField::b_n`), bit for bit, for both dipoles with
    /// the seed's Earth and the aligned dipole with the IERS Earth.
    #[test]
    fn dipole_with_the_seed_earth_is_the_seed_model_bit_for_bit() {
        for (model, e) in [
            (FieldModel::Tilted, EarthModel::Seed),
            (FieldModel::Aligned, EarthModel::Seed),
            (FieldModel::Aligned, EarthModel::Iers),
        ] {
            let d = DipoleField::igrf13_2020(model);
            let mut f = EarthField::new(FieldSource::Dipole(d), earth(e));
            for (r, t) in positions() {
                let (a, b) = (f.b_n(&r, t), d.b_n(&r, t));
                for i in 0..3 {
                    assert_eq!(a[i].to_bits(), b[i].to_bits(), "{model:?} {e:?} t = {t}");
                }
            }
            assert_eq!(f.sizing_dipole(), Some(d));
        }
    }

    /// Truth: A_ENᵀ b(A_EN r) computed here from adcs_core (`a_en_full`, no cache), for the tilted
    /// dipole and IGRF-14 on the IERS Earth, IGRF on the seed's Earth (a_en_seed).
    #[test]
    fn earth_fixed_models_are_rotated_by_the_earth_orientation() {
        let d = DipoleField::igrf13_2020(FieldModel::Tilted);
        let year = Epoch::default().decimal_year(0.0);
        let igrf = Igrf::at_decimal_year(year, 13).unwrap();
        let iers = earth(EarthModel::Iers);
        let mut fd = EarthField::new(FieldSource::Dipole(d), iers);
        let mut fi = EarthField::new(FieldSource::Igrf(Box::new(igrf.clone())), iers);
        let mut fs = EarthField::new(FieldSource::Igrf(Box::new(igrf.clone())), earth(EarthModel::Seed));
        for (r, t) in positions() {
            let a = iers.a_en_full(t);
            let want_d = a.transpose() * d.b_earth_fixed(&(a * r));
            let want_i = a.transpose() * igrf.field_itrf_t(&(a * r));
            let a0 = crate::earth::a_en_seed(t);
            let want_s = a0.transpose() * igrf.field_itrf_t(&(a0 * r));
            // the interpolated Q(t) of the cache is within 1e-12 rad of the full series
            assert!((fd.b_n(&r, t) - want_d).norm() < 1e-10 * want_d.norm(), "t = {t}");
            assert!((fi.b_n(&r, t) - want_i).norm() < 1e-10 * want_i.norm(), "t = {t}");
            assert!((fs.b_n(&r, t) - want_s).norm() < 1e-12 * want_s.norm(), "t = {t}");
            // IGRF is not the dipole: tens of percent apart somewhere, never wildly
            assert!(want_i.norm() > 1e-5 && want_i.norm() < 7e-5);
        }
        // the sizing dipole is IGRF's own degree 1
        let s = fi.sizing_dipole().unwrap();
        let g = Vector3::new(igrf.g_nt(1, 1), igrf.h_nt(1, 1), igrf.g_nt(1, 0));
        assert_eq!(s, DipoleField::new(FieldModel::Tilted, g.z, g.x, g.y).unwrap());
        assert!((s.b0_t() - g.norm() * 1e-9).abs() < 1e-18);
    }

    /// The cache is no part of the value: a used field equals a fresh one and its clone.
    #[test]
    fn equality_ignores_the_cache() {
        let igrf = Igrf::at_decimal_year(2026.0, 13).unwrap();
        let fresh = EarthField::new(FieldSource::Igrf(Box::new(igrf)), earth(EarthModel::Iers));
        let mut used = fresh.clone();
        used.b_n(&Vector3::new(7e6, 0.0, 0.0), 5000.0);
        assert_eq!(used, fresh);
        let other = EarthField::new(fresh.model().clone(), earth(EarthModel::Seed));
        assert_ne!(other, fresh);
    }
}
