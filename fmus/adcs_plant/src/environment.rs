//! The environment at one instant (orbit position, geomagnetic field, gravity-gradient factor)
//! as the torque models read it, and the Sun and Moon the plant outputs.
//!
//! The world (issue 16, `PlantParams::world`): the orbit is Keplerian (the seed's), integrated
//! with J2 ([`crate::orbit_j2`]) or SGP4 from a TLE ([`crate::orbit_sgp4`]); the field is one of
//! the seed's dipoles (`adcs_core::field::DipoleField`) or IGRF-14 (`adcs_core::igrf`) at the
//! epoch's date, fixed to the Earth; the Earth is the seed's (uniform rotation about Z_N) or the
//! IERS Earth (`adcs_core::earth`), which turns the tilted dipole too: the model's field on its
//! Earth is `adcs_core::earth_field::EarthField`, the type the GNC carries onboard (the same code
//! for truth and onboard model), plus the unmodelled field. Nothing here depends on
//! the attitude, so the integrator evaluates it once per distinct stage time.
//!
//! With the seed's world (Kepler, seed Earth, dipole) every value is computed by the same code
//! as before the real world existed: bit for bit the same.

use crate::orbit::{KeplerOrbit, OrbitState};
use crate::orbit_j2::J2Orbit;
use crate::orbit_sgp4::Sgp4Orbit;
use crate::params::{OrbitModel, ParamError, PlantParams};
use adcs_core::constants::MU_EARTH_M3_S2;
use adcs_core::earth_field::{EarthField, FieldSource};
use adcs_core::eclipse::illumination;
use adcs_core::ephemeris::SunMoon;
use adcs_core::field::DipoleField;
use adcs_core::time::Epoch;
use adcs_core::unmodelled_field::UnmodelledField;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The exogenous quantities at time `t_s`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Environment {
    /// Time since epoch [s].
    pub t_s: f64,
    /// Orbit position and velocity.
    pub orbit: OrbitState,
    /// Unit vector from the Earth's centre to the spacecraft, inertial.
    pub r_hat_n: Vector3<f64>,
    /// 3μ/|r|³ [1/s²], the factor of the gravity-gradient torque.
    pub gg_factor_s2: f64,
    /// Geomagnetic field, inertial [T].
    pub b_n_t: Vector3<f64>,
}

/// How the orbit is propagated.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Propagator {
    /// `orbit` of the model, Kepler's equation.
    Kepler,
    J2(Box<J2Orbit>),
    Sgp4(Box<Sgp4Orbit>),
}

/// Orbit, field and Earth models together.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EnvironmentModel {
    /// The Kepler orbit of the elements at t = 0 (flown with `orbit_model` 0; its period is the
    /// nominal orbit period in every world).
    pub orbit: KeplerOrbit,
    pub propagator: Propagator,
    /// The model's field on its Earth (`adcs_core::earth_field`, the GNC's onboard type): a
    /// dipole or IGRF-14 at the epoch's date (its coefficients held over the run: their secular
    /// change is < 0.3 nT a day) on the seed's or the IERS Earth.
    pub field: EarthField,
    /// The field no model has (added to `field`; none when its σ is 0).
    pub unmodelled: UnmodelledField,
    pub epoch: Epoch,
    /// Why the last propagation failed (SGP4: a decayed orbit), if it did; the state is held.
    failure: Option<String>,
    /// The last state SGP4 gave (held after a failure).
    last_sgp4: Option<OrbitState>,
}

impl EnvironmentModel {
    /// The models of validated parameters; a refused orbit (J2 perigee below the surface, a
    /// malformed or too old TLE) is refused with the variable it comes from.
    pub fn new(params: &PlantParams) -> Result<Self, ParamError> {
        let w = &params.world;
        let source = match params.field_model.dipole() {
            Some(model) => FieldSource::Dipole(
                DipoleField::new(model, params.field_g10_nt, params.field_g11_nt, params.field_h11_nt).ok_or_else(
                    || ParamError {
                        variable: "field_g10".into(),
                        message: "field_g10, field_g11, field_h11 refused: no dipole can be formed".into(),
                    },
                )?,
            ),
            None => FieldSource::Igrf(Box::new(w.igrf()?.0)),
        };
        let propagator = match w.orbit_model {
            OrbitModel::Kepler => Propagator::Kepler,
            OrbitModel::J2 => {
                let orbit = J2Orbit::new(&params.orbit, w.orbit_j2, adcs_core::constants::R_EARTH_M)
                    .map_err(|message| ParamError { variable: "orbit_j2".into(), message })?;
                Propagator::J2(Box::new(orbit))
            }
            OrbitModel::Sgp4 => {
                let orbit =
                    Sgp4Orbit::new(&w.orbit_tle_line1, &w.orbit_tle_line2, w.epoch_jd_utc, w.orbit_tle_max_age_d)
                        .map_err(|message| ParamError { variable: "orbit_tle_line1".into(), message })?;
                Propagator::Sgp4(Box::new(orbit))
            }
        };
        Ok(EnvironmentModel {
            orbit: KeplerOrbit::new(&params.orbit),
            propagator,
            field: EarthField::new(source, w.earth()?),
            unmodelled: w.unmodelled_field()?,
            epoch: w.epoch()?,
            failure: None,
            last_sgp4: None,
        })
    }

    /// The same models as `other` (parameters, coefficients, orbit model), whatever the state of
    /// their propagation (a restored plant's J2 orbit is at another node than a fresh one's).
    pub fn same_model(&self, other: &EnvironmentModel) -> bool {
        let propagators = match (&self.propagator, &other.propagator) {
            (Propagator::Kepler, Propagator::Kepler) => true,
            (Propagator::J2(a), Propagator::J2(b)) => a.same_model(b) && a.verify_node().is_ok(),
            (Propagator::Sgp4(a), Propagator::Sgp4(b)) => a.spec() == b.spec(),
            _ => false,
        };
        propagators
            && self.orbit == other.orbit
            && self.field == other.field
            && self.unmodelled.same_model(&other.unmodelled)
            && self.unmodelled.check_state().is_ok()
            && self.epoch == other.epoch
    }

    /// Why the last propagation failed, if it did (the orbit is then held where it was).
    pub fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }

    /// The environment at `t_s`, Kepler's equation solved from a cold start.
    pub fn at(&mut self, t_s: f64) -> Environment {
        let orbit = match self.propagated(t_s) {
            Some(o) => o,
            None => self.orbit.state_at(t_s),
        };
        self.complete(t_s, orbit)
    }

    /// The environment at `t_s`, Kepler's equation warm-started from `near` (same result to
    /// rounding; one Newton step instead of two or three within a 0.1 s step).
    pub fn at_near(&mut self, t_s: f64, near: &Environment) -> Environment {
        let orbit = self.orbit_near(t_s, near);
        self.complete(t_s, orbit)
    }

    /// The orbit state at `t_s`: the J2 or SGP4 propagation, or Kepler warm-started from `near`.
    fn orbit_near(&mut self, t_s: f64, near: &Environment) -> OrbitState {
        match self.propagated(t_s) {
            Some(o) => o,
            None => self.orbit.state_near(t_s, &near.orbit, near.t_s),
        }
    }

    /// The environment at the two new RK4 stage times of an internal step from `start`: its
    /// midpoint `t_mid_s` and its end `t_end_s`. With IGRF-14 (`field_model` 2) the field at the
    /// midpoint is the mean of the field at the two ends instead of a third evaluation of the
    /// degree-13 series (the cost of the real world, issue 16); the orbit, the gravity gradient
    /// and everything else stay exact there. The error this adds to the field is the
    /// interpolation remainder `h²/8 max|b̈|` along the orbit: below 1e-12 T (0.001 nT) for the
    /// default 0.1 s step in LEO (test `igrf_midpoint_interpolation_error_is_bounded`), against
    /// the 30 nT of the field no model has. The dipoles are evaluated at both stages, bit for bit
    /// as before.
    pub fn stages(&mut self, start: &Environment, t_mid_s: f64, t_end_s: f64) -> (Environment, Environment) {
        if !matches!(self.field.model(), FieldSource::Igrf(_)) {
            let mid = self.at_near(t_mid_s, start);
            let end = self.at_near(t_end_s, start);
            return (mid, end);
        }
        let mid_orbit = self.orbit_near(t_mid_s, start);
        let end = self.at_near(t_end_s, start);
        let mid = Self::with_field(t_mid_s, mid_orbit, 0.5 * (start.b_n_t + end.b_n_t));
        (mid, end)
    }

    /// The J2 or SGP4 state at `t_s`; `None` for Kepler. A failed SGP4 propagation keeps the
    /// last good state and records why.
    fn propagated(&mut self, t_s: f64) -> Option<OrbitState> {
        match &mut self.propagator {
            Propagator::Kepler => None,
            Propagator::J2(j2) => Some(j2.propagate_to(t_s)),
            Propagator::Sgp4(sgp4) => match sgp4.state_at(t_s) {
                Ok(state) => {
                    self.last_sgp4 = Some(state);
                    Some(state)
                }
                Err(why) => {
                    self.failure.get_or_insert(format!("SGP4 at t = {t_s} s: {why}"));
                    self.last_sgp4
                }
            },
        }
    }

    fn complete(&mut self, t_s: f64, orbit: OrbitState) -> Environment {
        let b_n_t = self.b_n(&orbit.r_n_m, t_s);
        Self::with_field(t_s, orbit, b_n_t)
    }

    fn with_field(t_s: f64, orbit: OrbitState, b_n_t: Vector3<f64>) -> Environment {
        let r_m = orbit.r_n_m.norm();
        Environment {
            t_s,
            orbit,
            r_hat_n: orbit.r_n_m / r_m,
            gg_factor_s2: 3.0 * MU_EARTH_M3_S2 / (r_m * r_m * r_m),
            b_n_t,
        }
    }

    /// The field at `r_n_m`, inertial [T]: the model's, plus the unmodelled field when its σ is
    /// not 0 (with σ = 0 nothing is added: the seed's world stays bit for bit).
    fn b_n(&mut self, r_n_m: &Vector3<f64>, t_s: f64) -> Vector3<f64> {
        let b = self.field.b_n(r_n_m, t_s);
        if self.unmodelled.sigma_t() > 0.0 {
            b + self.unmodelled.b_n_t(t_s)
        } else {
            b
        }
    }

    /// Unit vectors from the spacecraft at `r_n_m` to the Sun and the Moon, and the spacecraft's
    /// illumination (1 sunlit, 0 umbra, the visible fraction of the solar disc in penumbra), at
    /// `t_s` (`adcs_core::ephemeris`, `adcs_core::eclipse`; about 1.4 µs).
    pub fn sky(&self, r_n_m: &Vector3<f64>, t_s: f64) -> (Vector3<f64>, Vector3<f64>, f64) {
        let sm = SunMoon::at(self.epoch.jd_tt(t_s));
        (sm.sun_from(r_n_m), sm.moon_from(r_n_m), illumination(r_n_m, &sm.r_sun_n_m))
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::params::PlantField;
    use adcs_core::constants::*;
    use adcs_core::field::FieldModel;
    use std::f64::consts::PI;

    impl EnvironmentModel {
        /// The dipole of a dipole world (tests only).
        fn dipole(&self) -> &DipoleField {
            match self.field.model() {
                FieldSource::Dipole(d) => d,
                FieldSource::Igrf(_) => panic!("not a dipole world"),
            }
        }
    }

    /// Small deterministic generator for test inputs (SplitMix64).
    pub(crate) struct TestRng(pub u64);
    impl TestRng {
        pub(crate) fn uniform(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        pub(crate) fn unit_vector(&mut self) -> Vector3<f64> {
            let z = 2.0 * self.uniform() - 1.0;
            let phi = 2.0 * PI * self.uniform();
            let s = (1.0 - z * z).sqrt();
            Vector3::new(s * phi.cos(), s * phi.sin(), z)
        }
    }

    /// The seed's world with a dipole of `field_model`.
    fn model(field_model: FieldModel, i_deg: f64, e: f64) -> EnvironmentModel {
        let mut p = PlantParams::seed_world();
        p.field_model = match field_model {
            FieldModel::Aligned => PlantField::Aligned,
            FieldModel::Tilted => PlantField::Tilted,
        };
        p.orbit.i_rad = i_deg.to_radians();
        p.orbit.e = e;
        EnvironmentModel::new(&p).unwrap()
    }

    /// `stages` with IGRF-14 (degree 13, IERS Earth, no unmodelled field): the end stage is the
    /// exact environment and the midpoint's orbit is exact; the midpoint's field, the mean of
    /// the ends', differs from the series evaluated there by less than 1e-12 T (0.001 nT) for
    /// 0.1 s internal steps over two orbits at 40° and 98° inclination. Truth: the series itself
    /// at the midpoint (the interpolation remainder is h²/8 |b̈| ≈ 2e-13 T for the dipole's
    /// twice-per-orbit variation of 30 µT: (0.1 s)²/8 · 3e-5 T · (4π / 5677 s)²). With a dipole
    /// `stages` is `at_near` at both stages, bit for bit.
    #[test]
    fn igrf_midpoint_interpolation_error_is_bounded() {
        for i_deg in [40.0, 98.0] {
            let mut p = PlantParams::default();
            p.field_model = PlantField::Igrf;
            p.world.earth_orientation = adcs_core::earth::EarthModel::Iers;
            p.orbit.i_rad = f64::to_radians(i_deg);
            let mut m = EnvironmentModel::new(&p).unwrap();
            let mut exact = m.clone();
            let h = 0.1;
            let mut worst = 0.0f64;
            let mut t = 0.0;
            while t < 2.0 * 5677.0 {
                let start = exact.at(t);
                let (mid, end) = m.stages(&start, t + 0.5 * h, t + h);
                let mid_exact = exact.at_near(t + 0.5 * h, &start);
                let end_exact = exact.at_near(t + h, &start);
                assert_eq!((mid.orbit, end.b_n_t, end.orbit), (mid_exact.orbit, end_exact.b_n_t, end_exact.orbit));
                worst = worst.max((mid.b_n_t - mid_exact.b_n_t).amax());
                t += 3.7;
            }
            assert!(worst < 1e-12, "i = {i_deg}°: midpoint field error {worst:e} T");
            assert!(worst > 0.0);
        }
        let mut d = model(FieldModel::Tilted, 40.0, 0.0);
        let start = d.at(100.0);
        let (mid, end) = d.clone().stages(&start, 100.05, 100.1);
        assert_eq!((mid.b_n_t, end.b_n_t), (d.at_near(100.05, &start).b_n_t, d.at_near(100.1, &start).b_n_t));
    }

    /// The analytic dipole, written here from MISSION.md independently of adcs_core:
    /// B = (R_ref/r)³ B₀ [3 (m̂·r̂) r̂ − m̂], m̂ = (g11, h11, g10)/B₀ rotated by ω_E t about Z_N
    /// (tilted), or −Z_N (aligned).
    fn analytic_dipole(aligned: bool, r: &Vector3<f64>, t: f64) -> Vector3<f64> {
        let (g10, g11, h11) = (IGRF13_G10_NT, IGRF13_G11_NT, IGRF13_H11_NT);
        let b0 = (g10 * g10 + g11 * g11 + h11 * h11).sqrt() * 1e-9;
        let m = if aligned {
            Vector3::new(0.0, 0.0, -1.0)
        } else {
            let th = OMEGA_EARTH_RAD_S * t;
            let (x, y, z) = (g11 * 1e-9 / b0, h11 * 1e-9 / b0, g10 * 1e-9 / b0);
            Vector3::new(x * th.cos() - y * th.sin(), x * th.sin() + y * th.cos(), z)
        };
        let rn = r.norm();
        let u = r / rn;
        (6371.2e3 / rn).powi(3) * b0 * (3.0 * m.dot(&u) * u - m)
    }

    /// Truth: on the dipole axis the field is radial, on the magnetic equator it is horizontal
    /// (textbook dipole). Aligned model, polar circular orbit: the poles are at u = 90°, 270°,
    /// the equator at u = 0°, 180°. Tolerance 1e-12 on sin/cos of the angle to the vertical.
    #[test]
    fn aligned_field_vertical_at_poles_horizontal_at_equator() {
        let mut env = model(FieldModel::Aligned, 90.0, 0.0);
        let t_orb = env.orbit.period_s();
        for (frac, vertical) in [(0.0, false), (0.25, true), (0.5, false), (0.75, true)] {
            let s = env.at(frac * t_orb);
            let b_hat = s.b_n_t.normalize();
            if vertical {
                assert!(b_hat.cross(&s.r_hat_n).norm() < 1e-12, "u = {}", frac * 360.0);
            } else {
                assert!(b_hat.dot(&s.r_hat_n).abs() < 1e-12, "u = {}", frac * 360.0);
            }
        }
    }

    /// Truth: same property for the tilted dipole at positions placed on its axis and on its
    /// equator at arbitrary times.
    #[test]
    fn tilted_field_vertical_on_axis_horizontal_on_equator() {
        let env = model(FieldModel::Tilted, 40.0, 0.02);
        let mut rng = TestRng(7);
        for _ in 0..50 {
            let t = 1e5 * rng.uniform();
            let m_hat = env.dipole().m_hat_n(t);
            let r_pole = 7.0e6 * m_hat;
            let b = env.dipole().b_n(&r_pole, t);
            assert!(b.normalize().cross(&m_hat).norm() < 1e-12);
            let r_eq = 7.0e6 * m_hat.cross(&rng.unit_vector()).normalize();
            let b = env.dipole().b_n(&r_eq, t);
            assert!(b.normalize().dot(&r_eq.normalize()).abs() < 1e-12);
        }
    }

    /// Truth: the analytic formula above. 200 random positions (radius 6.4e6..4.2e7 m, time
    /// 0..1e5 s) for each model; relative tolerance 1e-13.
    #[test]
    fn field_equals_analytic_dipole_at_random_positions() {
        let mut rng = TestRng(2024);
        for (model_kind, aligned) in [(FieldModel::Aligned, true), (FieldModel::Tilted, false)] {
            let env = model(model_kind, 40.0, 0.02);
            for _ in 0..200 {
                let r = (6.4e6 + 3.56e7 * rng.uniform()) * rng.unit_vector();
                let t = 1e5 * rng.uniform();
                let want = analytic_dipole(aligned, &r, t);
                let got = env.dipole().b_n(&r, t);
                assert!((got - want).norm() <= 1e-13 * want.norm(), "{model_kind:?} r = {r}, t = {t}");
            }
        }
    }

    /// Truth: the analytic formula, at the plant's own orbit positions (the wiring orbit → field).
    #[test]
    fn environment_field_is_the_dipole_at_the_orbit_position() {
        for (model_kind, aligned) in [(FieldModel::Aligned, true), (FieldModel::Tilted, false)] {
            let mut env = model(model_kind, 40.0, 0.02);
            for k in 0..200 {
                let t = 85.1 * k as f64;
                let s = env.at(t);
                let want = analytic_dipole(aligned, &s.orbit.r_n_m, t);
                assert!((s.b_n_t - want).norm() <= 1e-13 * want.norm());
                let r = s.orbit.r_n_m.norm();
                assert!((s.gg_factor_s2 - 3.0 * MU_EARTH_M3_S2 / r.powi(3)).abs() < 1e-15 * s.gg_factor_s2);
            }
        }
    }

    /// Truth: along a circular polar orbit the aligned dipole's inertial components are
    /// B₀(R/r)³ (−1.5 sin 2u, 0, −0.5 + 1.5 cos 2u) (substitute r̂ = (cos u, 0, sin u) into
    /// the formula): a pure double-frequency signal, period T/2. Tolerance 1e-12 relative.
    #[test]
    fn polar_orbit_double_frequency_modulation() {
        let mut p = PlantParams::seed_world();
        p.field_model = PlantField::Aligned;
        p.orbit = crate::params::OrbitElements {
            a_m: 7.0e6,
            e: 0.0,
            i_rad: PI / 2.0,
            raan_rad: 0.0,
            argp_rad: 0.0,
            nu0_rad: 0.0,
        };
        let mut env = EnvironmentModel::new(&p).unwrap();
        let t_orb = env.orbit.period_s();
        let k = env.dipole().b0_t() * (R_FIELD_REF_M / 7.0e6).powi(3);
        for j in 0..100 {
            let t = j as f64 * t_orb / 100.0;
            let u = env.orbit.mean_motion_rad_s() * t;
            let want = k * Vector3::new(-1.5 * (2.0 * u).sin(), 0.0, -0.5 + 1.5 * (2.0 * u).cos());
            let got = env.at(t).b_n_t;
            assert!((got - want).norm() < 1e-12 * k, "t = {t}");
            assert!((got - env.at(t + 0.5 * t_orb).b_n_t).norm() < 1e-12 * k);
        }
    }
}
