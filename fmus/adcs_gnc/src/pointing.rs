//! Inertial pointing: PD on the DCM error, torque allocation to the wheel (Z) and the
//! magnetorquers, and magnetic unloading of the wheel (M&C §7.2 PD control, §7.4.2 momentum
//! management with magnetic torquers).
//!
//! **Signs.** A_err = A_est A_targetᵀ (= A_BT, body relative to target) ≈ I − [θ×], so θ is the
//! rotation (body axes) that takes the target frame to the body frame. The PD torque on the
//! body is τ = −kp∘θ − kd∘ω (∘ element-wise), which drives θ and ω to zero.
//! For large errors the rate term is written τ = −kd∘(ω − ω_c) with ω_c = −sat((kp/kd)∘θ, ω_max):
//! identical to the PD while |kp θ/kd| ≤ ω_max on each axis, a slew-rate limit beyond.
//!
//! **Allocation** (see [`allocate`]): the wheel supplies the Z torque and, where b̂ has a Z
//! component, the part of the demand along b̂ that magnetorquers cannot produce; the
//! magnetorquers m = b × τ_m / ‖b‖² (m ⟂ b) the rest, saturated keeping the direction;
//! magnetic unloading enters as the wish ḣ = −k_u (h_rw − h_target), weighted by μ against
//! exact body torque. With μ → ∞ it is the plain scheme m = b × (τx, τy, −k_u(h − h_t))/‖b‖²,
//! wheel ḣ = (m × b)_z − τ_z. `rw_torque_cmd` = ḣ (ICD: torque on the wheel about +Z_B, the
//! body feels −ḣ ẑ), clamped to ±rw_torque_max and to zero where it would push |h_rw|
//! beyond rw_h_max.

use crate::bdot::{clamp_each_axis, saturate_keep_direction};
use adcs_core::attitude::rotation_vector_of;
use adcs_core::constants::MU_EARTH_M3_S2;
use nalgebra::{Matrix3, Vector3};

/// θ, the rotation vector of A_err = A_est A_targetᵀ [rad] (‖θ‖ ≤ π, the principal angle):
/// the small-angle vector for small errors, and unlike it (sin‖θ‖ θ̂) not shrinking again
/// towards 180°, where a slew must start fastest.
pub fn attitude_error(a_bn_est: &Matrix3<f64>, a_target_bn: &Matrix3<f64>) -> Vector3<f64> {
    rotation_vector_of(&(a_bn_est * a_target_bn.transpose()))
}

/// PD torque with the slew-rate limit described above [N m]: inside the limit τ = −kp∘θ − kd∘ω;
/// beyond it τ = −kd∘(ω − ω_c) with ω_c = −(kp/kd)∘θ scaled down as a whole until every
/// |ω_c,i| ≤ `rate_limit`ᵢ, so that the slew keeps the direction of the unsaturated command
/// (near the eigenaxis) instead of clipping each axis on its own.
pub fn pd_torque(
    theta: &Vector3<f64>,
    omega: &Vector3<f64>,
    kp: &Vector3<f64>,
    kd: &Vector3<f64>,
    rate_limit: &Vector3<f64>,
) -> Vector3<f64> {
    pd_torque_braking(theta, omega, kp, kd, rate_limit, &Vector3::repeat(f64::INFINITY))
}

/// [`pd_torque`] whose rate command also respects a braking distance: each |ω_c,i| ≤
/// √(2 aᵢ |θᵢ|), the rate from which the deceleration `accel`ᵢ [rad/s²] (what the actuators
/// can give about that axis) stops the body at the target, scaled as a whole like the rate
/// limit. Where the PD's own command (kp/kd)∘θ is below both (small errors) it is the PD.
pub fn pd_torque_braking(
    theta: &Vector3<f64>,
    omega: &Vector3<f64>,
    kp: &Vector3<f64>,
    kd: &Vector3<f64>,
    rate_limit: &Vector3<f64>,
    accel: &Vector3<f64>,
) -> Vector3<f64> {
    let w_pd = Vector3::from_fn(|i, _| -kp[i] / kd[i] * theta[i]);
    let over = (0..3)
        .map(|i| {
            let braking = (2.0 * accel[i] * theta[i].abs()).sqrt();
            w_pd[i].abs() / rate_limit[i].min(braking)
        })
        .filter(|x| !x.is_nan())
        .fold(0.0, f64::max);
    if over <= 1.0 {
        Vector3::from_fn(|i, _| -kp[i] * theta[i] - kd[i] * omega[i])
    } else {
        let w_c = w_pd / over;
        Vector3::from_fn(|i, _| -kd[i] * (omega[i] - w_c[i]))
    }
}

/// The slew-rate limit with the wheel's momentum in it: turning the wheel's momentum h ẑ at a
/// rate ω⟂ about X/Y takes the torque |ω⟂ × h ẑ| = |h| ω⟂ from outside the body (the
/// magnetorquers), so the X/Y limits are lowered to `gyro_torque_nm` / |h| where that is
/// smaller; Z is unchanged (turning about the wheel axis does not turn its momentum).
/// `gyro_torque_nm` ≤ 0 or not finite: `rate_limit` unchanged.
pub fn gyroscopic_rate_limit(rate_limit: &Vector3<f64>, h_rw_nms: f64, gyro_torque_nm: f64) -> Vector3<f64> {
    if !(gyro_torque_nm > 0.0 && gyro_torque_nm.is_finite() && h_rw_nms.is_finite()) {
        return *rate_limit;
    }
    // h = 0: w = +∞, the limits unchanged
    let w = gyro_torque_nm / h_rw_nms.abs();
    Vector3::new(rate_limit.x.min(w), rate_limit.y.min(w), rate_limit.z)
}

/// Gravity-gradient torque 3μ/r³ r̂_B × (J r̂_B) [N m].
pub fn gravity_gradient_torque(a_bn: &Matrix3<f64>, r_n_m: &Vector3<f64>, inertia: &Matrix3<f64>) -> Vector3<f64> {
    let r = r_n_m.norm();
    if !(r > 0.0 && r.is_finite()) {
        return Vector3::zeros();
    }
    let rb = a_bn * (r_n_m / r);
    3.0 * MU_EARTH_M3_S2 / (r * r * r) * rb.cross(&(inertia * rb))
}

/// Limits the allocation knows.
#[derive(Clone, Copy, Debug)]
pub struct ActuatorLimits {
    pub mtq_max_am2: f64,
    pub rw_torque_max_nm: f64,
    pub rw_h_max_nms: f64,
}

/// Result of the allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Allocation {
    pub m_cmd_b_am2: Vector3<f64>,
    /// ḣ, torque on the wheel about +Z_B [N m] (the body feels −ḣ ẑ).
    pub rw_torque_cmd_nm: f64,
    /// Magnetic torque m × b expected with the measured field [N m].
    pub tau_mtq_b_nm: Vector3<f64>,
}

/// Wheel torque limited to ±max and to zero where it would drive |h| beyond h_max.
pub fn limit_wheel_torque(cmd: f64, h_rw: f64, lim: &ActuatorLimits) -> f64 {
    let c = cmd.clamp(-lim.rw_torque_max_nm, lim.rw_torque_max_nm);
    if !c.is_finite() || (h_rw >= lim.rw_h_max_nms && c > 0.0) || (h_rw <= -lim.rw_h_max_nms && c < 0.0) {
        0.0
    } else {
        c
    }
}

/// Allocates the body torque demand `tau` (N m, body) to the magnetorquers and the wheel.
///
/// `tau_w_unload` is the body Z torque τ_u = k_u (h − h_target) the unloading asks of the
/// wheel (ḣ = −τ_u drives h to its target), `mu` ≥ 0 the weight of that wish against exact
/// body torque. The wheel's share τ_w (body feels τ_w ẑ) minimises
/// (b̂·τ − τ_w b̂_z)² + μ (τ_w − τ_u)², i.e. τ_w = (b̂_z (b̂·τ) + μ τ_u)/(b̂_z² + μ): where b̂_z is
/// large the wheel supplies the component of τ along b̂ that the magnetorquers cannot make,
/// and the body torque is exact; where b̂ ⟂ Z it only unloads. With s = b̂_z²/(b̂_z² + μ) the
/// magnetorquers get τ_m = (τ_x, τ_y, s (τ_z − τ_w) − (1 − s) τ_u) as m = b × τ_m / ‖b‖²
/// (m ⟂ b), saturated keeping the direction (for s = 1, τ_m = τ − τ_w ẑ, which is ⟂ b), and the
/// wheel finally takes the Z balance ḣ = (m × b)_z − τ_z, so the body feels τ_z about Z.
/// μ → ∞ gives the plain scheme: m = b × (τ_x, τ_y, −k_u(h − h_t))/‖b‖², wheel takes Z.
/// `b_b_t` = None (no usable field): zero dipole, the wheel still takes Z.
pub fn allocate(
    tau: &Vector3<f64>,
    tau_w_unload: f64,
    mu: f64,
    b_b_t: Option<&Vector3<f64>>,
    h_rw: f64,
    lim: &ActuatorLimits,
) -> Allocation {
    let (m, tau_mtq) = match b_b_t {
        Some(b) if b.norm_squared() > 0.0 && b.iter().all(|x| x.is_finite()) => {
            let bh = b.normalize();
            // s = b̂_z²/(b̂_z² + μ): 1 where the wheel can supply the along-b part, 0 where not
            let (tau_w, s_w) = if mu.is_finite() && bh.z * bh.z + mu > 0.0 {
                let den = bh.z * bh.z + mu;
                ((bh.z * bh.dot(tau) + mu * tau_w_unload) / den, bh.z * bh.z / den)
            } else {
                (tau_w_unload, 0.0)
            };
            let tau_w = tau_w.clamp(-lim.rw_torque_max_nm, lim.rw_torque_max_nm);
            let demand = Vector3::new(tau.x, tau.y, s_w * (tau.z - tau_w) - (1.0 - s_w) * tau_w_unload);
            let m = saturate_keep_direction(&(b.cross(&demand) / b.norm_squared()), lim.mtq_max_am2);
            (m, m.cross(b))
        }
        _ => (Vector3::zeros(), Vector3::zeros()),
    };
    let rw = limit_wheel_torque(tau_mtq.z - tau.z, h_rw, lim);
    Allocation { m_cmd_b_am2: m, rw_torque_cmd_nm: rw, tau_mtq_b_nm: tau_mtq }
}

/// Momentum dump before the slew (cross-product law, M&C §7.4.2). With ΔH = Jω + (h − h_t)ẑ,
/// the angular momentum of body + wheel in body axes less the wheel's target, the dipole
/// m = k_u (ΔH × b)/‖b‖² gives the magnetic torque m × b = −k_u (I − b̂b̂ᵀ) ΔH, so
/// d‖ΔH‖²/dt = −2k_u ‖(I − b̂b̂ᵀ)ΔH‖² ≤ 0 (inertially, with ΔH expressed in N). Each axis is
/// clamped to ±`mtq_max` on its own (not scaled keeping the direction): ΔH·(m × b) =
/// −m·(ΔH × b) stays ≤ 0 because every mᵢ keeps the sign of (ΔH × b)ᵢ, and a saturated dump
/// then uses the whole box of dipoles (bang-bang per axis, the steepest descent of ‖ΔH‖ the
/// box allows), like the B-dot. Over the failing cases of the default campaign the dumps were
/// 7 % shorter (3577 against 3830 s on average). The wheel absorbs the magnetic Z torque and damps the body Z rate:
/// ḣ = (m × b)_z + k_z ω_z, so the body feels −k_z ω_z about Z. No attitude control: the body
/// is only kept slow while the momentum leaves. `b_b_t` = None: zero dipole, the wheel still
/// damps Z.
#[allow(clippy::too_many_arguments)]
pub fn dump_momentum(
    omega: &Vector3<f64>,
    inertia: &Matrix3<f64>,
    h_rw: f64,
    h_target: f64,
    k_u: f64,
    k_z: f64,
    b_b_t: Option<&Vector3<f64>>,
    lim: &ActuatorLimits,
) -> Allocation {
    let dh = inertia * omega + (h_rw - h_target) * Vector3::z();
    dump_momentum_vector(&dh, omega.z, h_rw, k_u, k_z, b_b_t, lim)
}

/// [`dump_momentum`] for a given momentum error `dh` (body axes) [N m s]: m = k_u (ΔH × b)/‖b‖²
/// (each axis clamped), wheel ḣ = (m × b)_z + k_z ω_z.
pub fn dump_momentum_vector(
    dh: &Vector3<f64>,
    omega_z: f64,
    h_rw: f64,
    k_u: f64,
    k_z: f64,
    b_b_t: Option<&Vector3<f64>>,
    lim: &ActuatorLimits,
) -> Allocation {
    let (m, tau_mtq) = match b_b_t {
        Some(b) if b.norm_squared() > 0.0 && b.iter().all(|x| x.is_finite()) => {
            let m = clamp_each_axis(&(k_u * dh.cross(b) / b.norm_squared()), lim.mtq_max_am2);
            (m, m.cross(b))
        }
        _ => (Vector3::zeros(), Vector3::zeros()),
    };
    let rw = limit_wheel_torque(tau_mtq.z + k_z * omega_z, h_rw, lim);
    Allocation { m_cmd_b_am2: m, rw_torque_cmd_nm: rw, tau_mtq_b_nm: tau_mtq }
}

#[cfg(test)]
mod tests {
    use super::*;
    use adcs_core::attitude::dcm_from_rotation_vector;

    const LIM: ActuatorLimits = ActuatorLimits { mtq_max_am2: 30.0, rw_torque_max_nm: 26.5e-3, rw_h_max_nms: 18.0 };

    /// Truth: the formula τ = −kp∘θ − kd∘ω, element by element, to 1e-12 (small errors).
    #[test]
    fn pd_equals_formula() {
        let kp = Vector3::new(0.04, 0.05, 0.16);
        let kd = Vector3::new(4.0, 4.5, 6.0);
        let lim = Vector3::new(2e-3, 2e-3, 5e-3);
        for i in 0..50 {
            let f = i as f64;
            let phi = Vector3::new((0.3 * f).sin(), (0.7 * f).cos(), (1.1 * f).sin()) * 1e-3;
            let a_est = dcm_from_rotation_vector(&phi);
            let theta = attitude_error(&a_est, &Matrix3::identity());
            let w = Vector3::new((0.2 * f).cos(), (0.5 * f).sin(), (0.9 * f).cos()) * 1e-4;
            let tau = pd_torque(&theta, &w, &kp, &kd, &lim);
            let expect =
                Vector3::new(-kp.x * theta.x - kd.x * w.x, -kp.y * theta.y - kd.y * w.y, -kp.z * theta.z - kd.z * w.z);
            assert!((tau - expect).amax() < 1e-12);
            // θ is the rotation vector of A_est relative to the target (sign convention)
            assert!((theta - phi).norm() < 1e-8);
        }
        // beyond the rate limit the torque drives the rate towards −sign(θ) ω_max
        let tau = pd_torque(&Vector3::new(1.0, 0.0, 0.0), &Vector3::new(-2e-3, 0.0, 0.0), &kp, &kd, &lim);
        assert!(tau.x.abs() < 1e-15);
    }

    /// Truth: beyond the rate limit the command ω_c = −(kp/kd)∘θ is scaled as a whole: with
    /// ω = ω_c the torque is zero (1e-15), ω_c keeps the direction of the unsaturated command
    /// (1e-12) and no axis exceeds its limit.
    #[test]
    fn slew_rate_command_keeps_its_direction() {
        let kp = Vector3::new(0.04, 0.04, 0.16);
        let kd = Vector3::new(3.3, 3.3, 6.0);
        let lim = Vector3::new(1e-3, 1e-3, 5e-3);
        for i in 0..50 {
            let f = i as f64;
            let theta = Vector3::new((0.3 * f).sin(), (0.7 * f).cos(), (1.1 * f).sin()) * 2.0;
            let w_pd = Vector3::from_fn(|k, _| -kp[k] / kd[k] * theta[k]);
            let scale = (0..3).map(|k| w_pd[k].abs() / lim[k]).fold(0.0, f64::max);
            assert!(scale > 1.0);
            let w_c = w_pd / scale;
            assert!((0..3).all(|k| w_c[k].abs() <= lim[k] * (1.0 + 1e-12)));
            assert!(pd_torque(&theta, &w_c, &kp, &kd, &lim).amax() < 1e-15);
            // torque at rest along kd∘ω_c, i.e. the unsaturated direction per axis
            let tau = pd_torque(&theta, &Vector3::zeros(), &kp, &kd, &lim);
            let expect = Vector3::from_fn(|k, _| kd[k] * w_c[k]);
            assert!((tau - expect).norm() <= 1e-12 * expect.norm());
        }
    }

    /// Truth: the braking distance v²/2a — the rate command is √(2a|θ|) where that is below the
    /// rate limit and the PD's own command (θ = 0.1 rad about X, a = 3e-6 rad/s²: 7.746e-4 rad/s,
    /// torque zero there to 1e-15), the rate limit far out, the PD itself for small errors.
    #[test]
    fn slew_rate_command_respects_the_braking_distance() {
        let kp = Vector3::new(0.04, 0.04, 0.16);
        let kd = Vector3::new(3.3, 3.3, 6.0);
        let lim = Vector3::new(1e-3, 1e-3, 5e-3);
        let acc = Vector3::new(3e-6, 3e-6, 1e-4);
        let theta = Vector3::new(0.1, 0.0, 0.0);
        let w_c = -(2.0 * 3e-6 * 0.1f64).sqrt();
        let tau = pd_torque_braking(&theta, &Vector3::new(w_c, 0.0, 0.0), &kp, &kd, &lim, &acc);
        assert!(tau.amax() < 1e-15, "{tau:?}");
        // 2 rad: the braking rate 3.5e-3 is above the limit, which rules
        let tau = pd_torque_braking(&Vector3::new(2.0, 0.0, 0.0), &Vector3::new(-1e-3, 0.0, 0.0), &kp, &kd, &lim, &acc);
        assert!(tau.amax() < 1e-15, "{tau:?}");
        // 0.01 rad: (kp/kd)θ = 1.2e-4 < √(2a θ) = 2.4e-4: the PD
        let th = Vector3::new(0.01, -0.004, 0.002);
        let w = Vector3::new(1e-5, 2e-5, -3e-5);
        let pd = pd_torque(&th, &w, &kp, &kd, &Vector3::repeat(1.0));
        assert!((pd_torque_braking(&th, &w, &kp, &kd, &lim, &acc) - pd).norm() < 1e-18);
    }

    /// Truth: |h| ω⟂ ≤ the gyroscopic torque for the lowered X/Y limits (the torque ω × hẑ that
    /// turning the wheel's momentum takes, exact); Z and small momenta unchanged; 0 disables.
    #[test]
    fn gyroscopic_rate_limit_bounds_the_torque_of_turning_the_wheel() {
        let lim = Vector3::new(1e-3, 2e-3, 5e-3);
        for &h in &[-2.5, -0.3, 0.0, 0.1, 0.3, 1.2, 3.0] {
            let r = gyroscopic_rate_limit(&lim, h, 3e-4);
            assert_eq!(r.z, lim.z);
            for i in 0..2 {
                assert!(r[i] <= lim[i]);
                let w = Vector3::new(if i == 0 { r[i] } else { 0.0 }, if i == 1 { r[i] } else { 0.0 }, 0.0);
                assert!(w.cross(&(h * Vector3::z())).norm() <= 3e-4 * (1.0 + 1e-15), "h {h} axis {i}");
                // binding only where the plain limit would exceed the torque
                if lim[i] * h.abs() <= 3e-4 {
                    assert_eq!(r[i], lim[i]);
                } else {
                    assert!((r[i] * h.abs() - 3e-4).abs() < 1e-18);
                }
            }
            assert_eq!(gyroscopic_rate_limit(&lim, h, 0.0), lim);
        }
        assert_eq!(gyroscopic_rate_limit(&lim, f64::NAN, 3e-4), lim);
    }

    /// Truth: the rotation vector does not shrink towards 180° (the small-angle vector, sin θ θ̂,
    /// would): at 179° about a unit axis the error is 179° about that axis (1e-9 rad).
    #[test]
    fn attitude_error_is_the_rotation_vector() {
        let axis = Vector3::new(0.48, -0.6, 0.64);
        let phi = axis * 179f64.to_radians();
        let a_est = dcm_from_rotation_vector(&phi);
        assert!((attitude_error(&a_est, &Matrix3::identity()) - phi).norm() < 1e-9);
    }

    /// Truth: m ⟂ b (m = b × τ/‖b‖²), the body feels τ_z about Z (m×b)_z − ḣ = τ_z, and the
    /// X/Y torque is the part of τ_xy perpendicular to b (tolerances 1e-12 relative).
    #[test]
    fn allocation_perpendicular_and_wheel_takes_z() {
        let b = Vector3::new(2e-5, -1.5e-5, 3e-5);
        let tau = Vector3::new(1e-4, -2e-4, 5e-3);
        let a = allocate(&tau, 0.0, f64::INFINITY, Some(&b), 0.3, &LIM);
        assert!(a.m_cmd_b_am2.dot(&b).abs() < 1e-12 * a.m_cmd_b_am2.norm() * b.norm());
        let body_z = a.tau_mtq_b_nm.z - a.rw_torque_cmd_nm;
        assert!((body_z - tau.z).abs() < 1e-12 * tau.z.abs());
        let txy = Vector3::new(tau.x, tau.y, 0.0);
        let bh = b.normalize();
        let expect = txy - bh * bh.dot(&txy);
        assert!((a.tau_mtq_b_nm - expect).norm() < 1e-12 * expect.norm());
        // wheel clamp and momentum limit
        // with μ = 0 (no unloading wish) the body torque is exact in all three axes
        let a = allocate(&tau, 0.0, 0.0, Some(&b), 0.3, &LIM);
        assert!(a.m_cmd_b_am2.dot(&b).abs() < 1e-12 * a.m_cmd_b_am2.norm() * b.norm());
        let body = a.tau_mtq_b_nm - a.rw_torque_cmd_nm * Vector3::z();
        assert!((body - tau).norm() < 1e-12 * tau.norm(), "{body:?}");
        let a = allocate(&Vector3::new(0.0, 0.0, -1.0), 0.0, 0.05, Some(&b), 0.0, &LIM);
        assert_eq!(a.rw_torque_cmd_nm, 26.5e-3);
        let a = allocate(&Vector3::new(0.0, 0.0, -1.0), 0.0, 0.05, Some(&b), 18.0, &LIM);
        assert_eq!(a.rw_torque_cmd_nm, 0.0);
    }

    /// Truth: saturation scales m keeping direction; unloading torque reduces |h| (ḣ opposes h).
    #[test]
    fn saturation_and_unloading() {
        let b = Vector3::new(2e-5, -1.5e-5, 3e-5);
        let big = Vector3::new(1.0, -1.0, 0.0);
        let a = allocate(&big, 0.0, f64::INFINITY, Some(&b), 0.0, &LIM);
        let unsat = b.cross(&big) / b.norm_squared();
        assert!((a.m_cmd_b_am2.normalize() - unsat.normalize()).norm() < 1e-12);
        assert!((a.m_cmd_b_am2.amax() - 30.0).abs() < 1e-12);
        for &h in &[2.0, -2.0] {
            let a = allocate(&Vector3::zeros(), 1e-3 * h, 0.05, Some(&b), h, &LIM);
            assert!(a.rw_torque_cmd_nm * h < 0.0, "h = {h}: ḣ = {}", a.rw_torque_cmd_nm);
        }
        // no field: zero dipole, the wheel still takes Z
        let a = allocate(&Vector3::new(1e-4, 1e-4, 1e-3), 0.0, 0.05, None, 0.0, &LIM);
        assert_eq!(a.m_cmd_b_am2, Vector3::zeros());
        assert_eq!(a.rw_torque_cmd_nm, -1e-3);
    }

    /// Truth: the cross-product law of `dump_momentum` — unsaturated m ⟂ b and the magnetic
    /// torque is −k_u(I − b̂b̂ᵀ)ΔH (1e-12 relative); saturated, each axis at ±30 A m² with the
    /// sign of the linear law where that exceeds it; always ΔH·τ ≤ 0; and the
    /// wheel takes the magnetic Z torque plus k_z ω_z, so the body feels −k_z ω_z about Z;
    /// no field: zero dipole, the wheel still damps Z (exact).
    #[test]
    fn momentum_dump_opposes_the_momentum() {
        let j = Matrix3::from_diagonal(&Vector3::new(62.46, 81.04, 62.45));
        let b = Vector3::new(2e-5, -1.5e-5, 3e-5);
        let bh = b.normalize();
        for i in 0..50 {
            let f = i as f64;
            let w = Vector3::new((0.3 * f).sin(), (0.7 * f).cos(), (1.1 * f).sin()) * 1e-4;
            let h = (0.5 * f).cos() * 0.5;
            let dh = j * w + (h - 0.1) * Vector3::z();
            let a = dump_momentum(&w, &j, h, 0.1, 2e-3, 6.0, Some(&b), &LIM);
            let m = a.m_cmd_b_am2;
            let expect = -2e-3 * (dh - bh * bh.dot(&dh));
            let linear = 2e-3 * dh.cross(&b) / b.norm_squared();
            if m.amax() < 30.0 - 1e-9 {
                assert!(m.dot(&b).abs() <= 1e-12 * m.norm() * b.norm());
                assert!((a.tau_mtq_b_nm - expect).norm() <= 1e-12 * expect.norm());
            } else {
                for k in 0..3 {
                    let want = if linear[k].abs() > 30.0 { 30.0 * linear[k].signum() } else { linear[k] };
                    assert_eq!(m[k], want);
                }
            }
            assert!(dh.dot(&a.tau_mtq_b_nm) <= 0.0);
            let body_z = a.tau_mtq_b_nm.z - a.rw_torque_cmd_nm;
            assert!((body_z + 6.0 * w.z).abs() <= 1e-12 * (a.tau_mtq_b_nm.z.abs() + 6.0 * w.z.abs()));
        }
        let big = dump_momentum(&Vector3::zeros(), &j, 2.5, 0.0, 2e-3, 6.0, Some(&b), &LIM);
        // ΔH = 2.5 ẑ: ΔH × b = 2.5 (1.5e-5, 2e-5, 0) → both X and Y saturated, Z zero (bang-bang)
        assert_eq!(big.m_cmd_b_am2, Vector3::new(30.0, 30.0, 0.0));
        assert!(Vector3::new(0.0, 0.0, 2.5).dot(&big.tau_mtq_b_nm) < 0.0);
        let w = Vector3::new(0.0, 0.0, 1e-3);
        let none = dump_momentum(&w, &j, 1.0, 0.0, 2e-3, 6.0, None, &LIM);
        assert_eq!(none.m_cmd_b_am2, Vector3::zeros());
        assert_eq!(none.rw_torque_cmd_nm, 6e-3);
    }
}
