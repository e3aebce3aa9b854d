//! B-dot detumbling in the unit-vector form of Markley & Crassidis §7.5.1:
//! m = −(k/‖b‖) d(b̂)/dt, b̂ = b/‖b‖, with the gain sizing k = (4π/T_orb)(1 + sin ξ_m) J_min.
//!
//! With d(b̂)/dt ≈ −ω × b̂ the torque is m × b = −k (I − b̂b̂ᵀ) ω: it never adds energy
//! (ωᵀτ = −k ‖ω⊥‖² ≤ 0).
//!
//! **Filtered derivative.** H(s) = s/(τs + 1) = (1 − x/u)/τ where x is the first-order low-pass
//! of u: ẋ = (u − x)/τ, y = (u − x)/τ. Discretised **exactly for a piecewise-linear input**
//! (first-order hold between samples, any sample interval Δ > 0):
//! x⁺ = e x + (1 − e) u_k + c (u_{k+1} − u_k), e = exp(−Δ/τ), c = 1 − τ(1 − e)/Δ,
//! y = (u_{k+1} − x⁺)/τ. A ramp u = a t gives y = a exactly once the start transient is gone.

use adcs_core::constants::MU_EARTH_M3_S2;
use adcs_core::field::DipoleField;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The state of the filtered derivative of b̂ (body axes).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct DerivativeFilter {
    /// Low-pass state x.
    pub x: Vector3<f64>,
    /// Last input sample u_k.
    pub u_last: Vector3<f64>,
    /// Last output y = d(b̂)/dt estimate [1/s].
    pub y: Vector3<f64>,
    pub initialised: bool,
}

impl DerivativeFilter {
    /// Starts at rest on `u` (y = 0).
    pub fn reset(&mut self, u: &Vector3<f64>) {
        self.x = *u;
        self.u_last = *u;
        self.y = Vector3::zeros();
        self.initialised = true;
    }

    /// Feeds the sample `u` taken `dt` seconds after the previous one; returns y.
    pub fn update(&mut self, u: &Vector3<f64>, dt: f64, tau: f64) -> Vector3<f64> {
        if !self.initialised || !(dt > 0.0) || !dt.is_finite() {
            self.reset(u);
            return self.y;
        }
        let r = dt / tau;
        let e = (-r).exp();
        let one_minus_e = -(-r).exp_m1();
        // c = 1 − (1 − e)/r, by its series when r is small (cancellation)
        let c = if r < 1e-4 { r / 2.0 - r * r / 6.0 + r * r * r / 24.0 } else { 1.0 - one_minus_e / r };
        self.x = e * self.x + one_minus_e * self.u_last + c * (u - self.u_last);
        self.u_last = *u;
        self.y = (u - self.x) / tau;
        self.y
    }
}

/// m = −(k/‖b‖) ḃ̂, each axis then clamped to ±`mtq_max` on its own (not scaled keeping the
/// direction): every mᵢ keeps the sign of −ḃ̂ᵢ, so m·ḃ̂ ≤ 0 and the torque still dissipates
/// (ωᵀ(m × b) = m·(b × ω) = ‖b‖ m·ḃ̂ ≤ 0 with ḃ̂ = −ω × b̂), and a saturated command uses the
/// whole box of dipoles (bang-bang per axis): the dissipation 30‖ḃ̂‖₁ against 30‖ḃ̂‖₂²/‖ḃ̂‖∞
/// when scaled. Over 200 runs of the default campaign the handover came 14 % sooner on average
/// (4418 against 5158 s), on the default mission 0.717 against 0.856 orbit to ‖ω‖ ≤ 0.05 rad/s.
/// Returns zero for a zero or non-finite field or derivative.
pub fn bdot_dipole(k_nms: f64, b_b_t: &Vector3<f64>, bhat_dot: &Vector3<f64>, mtq_max_am2: f64) -> Vector3<f64> {
    let nb = b_b_t.norm();
    if !(nb > 0.0 && nb.is_finite() && bhat_dot.iter().all(|x| x.is_finite())) {
        return Vector3::zeros();
    }
    let m = clamp_each_axis(&(-(k_nms / nb) * bhat_dot), mtq_max_am2);
    if m.iter().all(|x| x.is_finite()) {
        m
    } else {
        Vector3::zeros()
    }
}

/// d(b̂)/dt in body axes made by the body's rate alone, b̂ × ω (dA/dt = −[ω×]A on a field
/// fixed in N): the B-dot's derivative from a rate estimate, without the field's own turn
/// along the orbit (≈ 2n) that the measured derivative also holds. Zero for a zero field.
pub fn bhat_rate_from_omega(b_b_t: &Vector3<f64>, omega_bn_b: &Vector3<f64>) -> Vector3<f64> {
    let nb = b_b_t.norm();
    if !(nb > 0.0) {
        return Vector3::zeros();
    }
    (b_b_t / nb).cross(omega_bn_b)
}

/// Clamps each component of `m` to ±`limit` on its own (signs kept, direction not): the
/// saturation of the B-dot and of the momentum dump, bang-bang per axis when saturated.
pub fn clamp_each_axis(m: &Vector3<f64>, limit: f64) -> Vector3<f64> {
    m.map(|x| x.clamp(-limit, limit))
}

/// Scales `m` so that its largest component is at most `limit`, keeping its direction.
pub fn saturate_keep_direction(m: &Vector3<f64>, limit: f64) -> Vector3<f64> {
    let peak = m.amax();
    if !peak.is_finite() {
        return Vector3::zeros();
    }
    if peak > limit {
        m * (limit / peak)
    } else {
        *m
    }
}

/// Wheel-assisted detumbling: the torque on the wheel ḣ = k_w ω_z that damps the body rate
/// about the wheel axis +Z_B (the body feels −k_w ω_z ẑ) [N m].
///
/// With V = ½ωᵀJω, J ω̇ = τ_ext − ω × (Jω + h ẑ) − ḣ ẑ gives V̇ = ωᵀτ_ext − ḣ ω_z, so the wheel
/// adds −k_w ω_z² ≤ 0 to the B-dot's dissipation: the momentum moves into the wheel. The command
/// is clamped to ±`torque_max` and set to zero where it would drive |h_rw| beyond `h_cap`
/// (the detumbling momentum budget). Zero for a non-finite input.
pub fn wheel_assist_torque(k_w_nms: f64, omega_z_rad_s: f64, h_rw_nms: f64, torque_max_nm: f64, h_cap_nms: f64) -> f64 {
    let c = (k_w_nms * omega_z_rad_s).clamp(-torque_max_nm, torque_max_nm);
    if !(c.is_finite() && h_rw_nms.is_finite())
        || (h_rw_nms >= h_cap_nms && c > 0.0)
        || (h_rw_nms <= -h_cap_nms && c < 0.0)
    {
        0.0
    } else {
        c
    }
}

/// Orbital period of a Keplerian orbit with semi-major axis `a_m` [s].
pub fn orbit_period_s(a_m: f64) -> f64 {
    2.0 * std::f64::consts::PI * (a_m * a_m * a_m / MU_EARTH_M3_S2).sqrt()
}

/// ξ_m, the minimum angle between the geomagnetic field and the orbit normal [rad].
///
/// For a centred dipole the field at the magnetic equator crossing is along the dipole axis,
/// and everywhere else on the orbit B·n̂ = −m̂·n̂ while ‖B‖ is larger, so the minimum over
/// the orbit is the angle between the dipole axis and the orbit normal, i.e. the orbit's
/// inclination to the geomagnetic equator. With the dipole tilted by θ_d from the pole and
/// the Earth turning under the orbit, that angle ranges over [|i − θ_d|, i + θ_d]; its
/// minimum |i − θ_d| is used (for i > 90° the supplement π − i takes the place of i).
pub fn xi_m_rad(orbit_i_rad: f64, field: &DipoleField) -> f64 {
    let m = field.m_hat_n(0.0);
    let tilt = m.z.abs().min(1.0).acos();
    let i_eff =
        if orbit_i_rad > std::f64::consts::FRAC_PI_2 { std::f64::consts::PI - orbit_i_rad } else { orbit_i_rad };
    (i_eff - tilt).abs()
}

/// The sizing formula k = (4π/T_orb)(1 + sin ξ_m) J_min [N m s] (M&C §7.5.1).
pub fn bdot_gain_sizing(orbit_a_m: f64, orbit_i_rad: f64, field: &DipoleField, j_min_kg_m2: f64) -> f64 {
    4.0 * std::f64::consts::PI / orbit_period_s(orbit_a_m) * (1.0 + xi_m_rad(orbit_i_rad, field).sin()) * j_min_kg_m2
}

#[cfg(test)]
mod tests {
    use super::*;
    use adcs_core::constants::*;
    use adcs_core::field::FieldModel;

    /// Truth: for a ramp input the exact-FOH discretisation of s/(τs+1) settles to the slope,
    /// for any step, including Δ = 1e-16 s (tolerance 1e-9 relative).
    #[test]
    fn derivative_of_a_ramp_is_its_slope() {
        for &dt in &[1e-16f64, 1e-3, 0.1, 0.7, 5.0] {
            let mut f = DerivativeFilter::default();
            let slope = Vector3::new(1.0, -2.0, 0.5);
            f.reset(&Vector3::zeros());
            // run long enough for e^{-t/τ} to vanish: the transient starts at y = 0
            let steps = ((60.0 / dt).ceil() as usize).min(2_000_000);
            let mut t = 0.0;
            let mut y = Vector3::zeros();
            for _ in 0..steps {
                t += dt;
                y = f.update(&(slope * t), dt, 0.5);
            }
            let expect = slope * (1.0 - (-t / 0.5f64).exp());
            assert!((y - expect).norm() < 1e-9 * slope.norm(), "dt {dt}: {y:?} vs {expect:?}");
        }
    }

    /// Truth: the law m ∝ −ḃ̂ — the dipole opposes ḃ̂ (m·ḃ̂ ≤ 0) and with ḃ̂ = −ω × b̂ the
    /// torque dissipates kinetic energy (ωᵀ(m × b) ≤ 0), saturated or not.
    #[test]
    fn command_opposes_bdot_and_dissipates() {
        let b = Vector3::new(2e-5, -1e-5, 3e-5);
        for i in 0..100 {
            let f = i as f64;
            let w = Vector3::new((0.3 * f).sin(), (0.7 * f).cos(), (1.1 * f).sin()) * 0.1;
            let bhat_dot = -w.cross(&b.normalize());
            for &k in &[1e-3, 0.2, 100.0] {
                let m = bdot_dipole(k, &b, &bhat_dot, 30.0);
                assert!(m.dot(&bhat_dot) <= 0.0);
                assert!(w.dot(&m.cross(&b)) <= 1e-30);
                assert!(m.amax() <= 30.0 + 1e-12);
            }
        }
    }

    /// Truth: the kinematics dA/dt = −[ω×]A at constant ω, A(t) = exp(−[ωt×])A₀ in closed form
    /// (`dcm_from_rotation_vector`), on a field fixed in N: the central difference of
    /// b̂_B(t) = A(t)b̂_N over ±1e-4 s equals `bhat_rate_from_omega` to 1e-10 (its error h²‖ω‖³/6 ≤ 1.3e-11
    /// for ‖ω‖ ≤ 0.21 rad/s);
    /// and the B-dot on it dissipates. A zero field gives zero.
    #[test]
    fn bhat_rate_is_the_kinematics_of_a_fixed_field() {
        use adcs_core::attitude::dcm_from_rotation_vector;
        let b_n = Vector3::new(2e-5, -1e-5, 3e-5);
        let a0 = dcm_from_rotation_vector(&Vector3::new(0.4, -1.1, 2.0));
        for i in 0..20 {
            let f = i as f64;
            let w = Vector3::new((0.3 * f).sin(), (0.7 * f).cos(), (1.1 * f).sin()) * 0.12;
            let bhat_b = |t: f64| (dcm_from_rotation_vector(&(w * t)) * a0 * b_n).normalize();
            let h = 1e-4;
            let fd = (bhat_b(h) - bhat_b(-h)) / (2.0 * h);
            let got = bhat_rate_from_omega(&(a0 * b_n), &w);
            assert!((got - fd).norm() < 1e-10, "{got:?} vs {fd:?}");
            let m = bdot_dipole(0.25, &(a0 * b_n), &got, 30.0);
            assert!(w.dot(&m.cross(&(a0 * b_n))) <= 1e-30);
        }
        assert_eq!(bhat_rate_from_omega(&Vector3::zeros(), &Vector3::x()), Vector3::zeros());
    }

    /// Truth: the B-dot's saturation is a clamp of each axis on its own — an unsaturated
    /// command is −(k/‖b‖)ḃ̂ exactly (1e-15 relative), a saturated axis is ±limit with the sign
    /// of −ḃ̂ᵢ, an unsaturated axis of a saturated command keeps its value; a non-finite
    /// derivative gives zero.
    #[test]
    fn bdot_saturates_each_axis_on_its_own() {
        let b = Vector3::new(2e-5, -1e-5, 3e-5);
        let nb = b.norm();
        let d = Vector3::new(1e-3, -2e-4, 5e-6);
        let small = bdot_dipole(1e-3, &b, &d, 30.0);
        assert!((small + 1e-3 / nb * d).norm() < 1e-15 * small.norm());
        let k = 2.0; // −(k/‖b‖)ḃ̂ = (−53.5, 10.7, −0.27) A m²: only X saturates
        let raw = -(k / nb) * d;
        let m = bdot_dipole(k, &b, &d, 30.0);
        for i in 0..3 {
            if raw[i].abs() > 30.0 {
                assert_eq!(m[i], 30.0 * raw[i].signum());
            } else {
                assert_eq!(m[i], raw[i]);
            }
        }
        assert_eq!(m.x, -30.0);
        assert_eq!(bdot_dipole(1.0, &b, &Vector3::new(f64::NAN, 0.0, 1.0), 30.0), Vector3::zeros());
    }

    /// Truth: saturation scales the vector (direction kept to 1e-12, largest axis = limit).
    #[test]
    fn saturation_keeps_direction() {
        let m = Vector3::new(300.0, -120.0, 45.0);
        let s = saturate_keep_direction(&m, 30.0);
        assert!((s.normalize() - m.normalize()).norm() < 1e-12);
        assert!((s.amax() - 30.0).abs() < 1e-12);
        assert_eq!(saturate_keep_direction(&Vector3::new(1.0, 2.0, 3.0), 30.0), Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(bdot_dipole(1.0, &Vector3::zeros(), &Vector3::x(), 30.0), Vector3::zeros());
    }

    /// Truth: V̇ = ωᵀτ_ext − ḣω_z — the wheel assist never adds energy (ḣ ω_z ≥ 0), equals
    /// k_w ω_z inside the limits (1e-15), is clamped to ±torque_max, and is zero where it would
    /// drive |h| beyond the budget, while it may always bring |h| back (exact).
    #[test]
    fn wheel_assist_dissipates_and_respects_limits() {
        let (tmax, cap) = (26.5e-3, 2.5);
        for i in 0..200 {
            let wz = ((0.37 * i as f64).sin()) * 0.1;
            let h = ((0.73 * i as f64).cos()) * 2.4;
            for &k in &[0.0, 0.1, 5.0, 1e3] {
                let c = wheel_assist_torque(k, wz, h, tmax, cap);
                assert!(c * wz >= 0.0, "k {k} wz {wz} h {h}: {c}");
                assert!(c.abs() <= tmax);
                if (k * wz).abs() <= tmax {
                    assert!((c - k * wz).abs() <= 1e-15);
                }
            }
        }
        assert_eq!(wheel_assist_torque(5.0, 1.0, 10.0, tmax, 30.0), tmax);
        assert_eq!(wheel_assist_torque(5.0, -1.0, -10.0, tmax, 30.0), -tmax);
        // at the budget: no further, but back is allowed
        assert_eq!(wheel_assist_torque(5.0, 0.01, cap, tmax, cap), 0.0);
        assert_eq!(wheel_assist_torque(5.0, -0.01, -cap, tmax, cap), 0.0);
        assert_eq!(wheel_assist_torque(5.0, -1e-3, cap, tmax, cap), -5e-3);
        assert_eq!(wheel_assist_torque(5.0, f64::NAN, 0.0, tmax, cap), 0.0);
        assert_eq!(wheel_assist_torque(5.0, 0.01, f64::NAN, tmax, cap), 0.0);
    }

    /// Truth: hand computation for the default scenario — T = 2π√(a³/μ) = 5676.8 s,
    /// tilt θ_d = acos(29404.8/29805.4) = 9.38°, ξ_m = 40° − 9.38°, J_min = 62.45 kg m²
    /// ⇒ k = 0.2087 N m s (tolerance 1e-3 relative).
    #[test]
    fn sizing_formula_default_scenario() {
        let field = DipoleField::igrf13_2020(FieldModel::Tilted);
        assert!((orbit_period_s(6878e3) - 5676.8).abs() < 0.1);
        let b0 = (IGRF13_G10_NT.powi(2) + IGRF13_G11_NT.powi(2) + IGRF13_H11_NT.powi(2)).sqrt();
        let tilt = (IGRF13_G10_NT.abs() / b0).acos();
        let xi = 40f64.to_radians() - tilt;
        assert!((xi_m_rad(40f64.to_radians(), &field) - xi).abs() < 1e-12);
        let k = bdot_gain_sizing(6878e3, 40f64.to_radians(), &field, 62.45);
        let expect = 4.0 * std::f64::consts::PI / 5676.8 * (1.0 + xi.sin()) * 62.45;
        assert!((k - expect).abs() < 1e-3 * expect, "{k}");
        eprintln!("B-dot sizing gain for the default scenario: k = {k:.4} N m s, ξ_m = {:.2}°", xi.to_degrees());
    }
}
