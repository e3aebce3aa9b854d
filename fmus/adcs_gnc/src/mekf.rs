//! Gyro-less multiplicative extended Kalman filter (Markley & Crassidis §6.2, the MEKF, with
//! the rate estimated from Euler's equations instead of gyros, as in M&C §6.2.4 / §3.3).
//!
//! **Conventions.** The reference attitude is the adcs_core quaternion `q_bn` (scalar-last,
//! A(q) = A_BN, A(q ⊗ p) = A(q) A(p)). The error state is δx = [δα; δω] (6), with
//! A_true = A(δq(δα)) A(q_ref) ≈ (I − [δα×]) A_ref (δα in body axes) and ω_true = ω_ref + δω.
//! After every update the error state is moved into the reference (the multiplicative reset
//! q ← δq(δα) ⊗ q, δq = [δα/2; 1]/‖·‖, ω ← ω + δω) and set back to zero.
//!
//! **Model.** q̇ = ½ [ω; 0] ⊗ q, J ω̇ = τ − ω × (J ω + h ẑ) − ḣ ẑ, with τ = m_cmd × b(t)
//! (+ gravity gradient 3μ/r³ r̂ × J r̂ when enabled), h(t) = h₀ + ḣ (t − t₀), ḣ the wheel
//! torque the GNC commanded. The field b(t) = A_ref(t) b_N,hold rotates with the estimated
//! body motion over the step, which removes the δα dependence of the magnetic torque.
//! **Linearised error dynamics** (continuous):
//! δα̇ = −[ω×] δα + δω + w_α,  δω̇ = F_ωα δα + J⁻¹([(Jω + hẑ)×] − [ω×]J) δω + w_ω,
//! F_ωα = J⁻¹ 3μ/r³ ([r̂×]J − [(Jr̂)×]) [r̂×] (gravity gradient), E[w wᵀ] = diag(q_α I, q_ω I) δ(t).
//! Discretised on each internal sub-step Δ ≤ 0.05 s as Φ = I + FΔ + (FΔ)²/2 and
//! Q_d = [[q_α Δ + q_ω Δ³/3, q_ω Δ²/2], [q_ω Δ²/2, q_ω Δ]] (white acceleration noise).
//!
//! **Updates.** For a unit vector measured in B (star or normalised field) with its reference
//! in N: ŝ = A_ref v, H = [[ŝ×], 0], y = s − ŝ, R = σ² I₃ (M&C's QUEST measurement model),
//! K = P Hᵀ (H P Hᵀ + R)⁻¹, Joseph form P ← (I − KH) P (I − KH)ᵀ + K R Kᵀ, then symmetrised.
//!
//! **How it is computed** (the same filter, to rounding; the test `structured_filter_equals_dense_formulation`
//! checks it against the dense 6×6 / 3-D textbook form):
//! - Φ from the blocks of F = [[A, I], [C, D]] (A = −[ω×], C = F_ωα, D = F_ωω) with
//!   F² = [[A² + C, A + D], [CA + DC, C + D²]]; then Φ P Φᵀ + Q_d on the upper triangle, mirrored
//!   (P exactly symmetric). Vectors are rotated by A(q) without forming the matrix.
//! - Each vector update in the plane orthogonal to ŝ: for an orthogonal pair t₁, t₂ ⊥ ŝ the
//!   rotated measurement [t₁ t₂ ŝ]ᵀy has H rows t₁ᵀ[ŝ×], t₂ᵀ[ŝ×] and a third row that is exactly
//!   zero (ŝᵀ[ŝ×] = 0), and R becomes σ² diag(‖t₁‖², ‖t₂‖², ‖ŝ‖²), so S is block-diagonal: the
//!   third component changes neither K, nor δx, nor P, and adds (ŝ·y)²/(‖ŝ‖²σ²) to yᵀS⁻¹y; the
//!   scale of t₁, t₂ cancels (K' = K₂ diag(‖t₁‖, ‖t₂‖)⁻¹), so they need no normalisation. The
//!   2×2 S₂ is inverted in closed form, and the Joseph form uses KH = [K H_α, 0]:
//!   (I − KH) P = P − K (P Hᵀ)ᵀ, then ((I − KH) P)(I − KH)ᵀ = (·) − ((·)_·α H_αᵀ) Kᵀ, plus K R Kᵀ,
//!   on the upper triangle, mirrored. The stars are processed one after the other, each with its
//!   reset, as before; the reset normalises δq ⊗ q once (δq's own normalisation is a scale).

use adcs_core::attitude::{least_aligned_axis, skew};
use adcs_core::constants::MU_EARTH_M3_S2;
use adcs_core::quaternion::Quat;
use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector4};
use serde::{Deserialize, Serialize};

/// Largest internal propagation sub-step [s]: one sub-step per 0.1 s GNC step (ω·dt ≤ 0.014 rad
/// at the largest tip-off rate; see the README for the accuracy against 0.05 s).
pub const MAX_SUBSTEP_S: f64 = 0.1;
/// Relative slack in ⌈h / MAX_SUBSTEP_S⌉, so that a step a rounding above 0.1 s is one sub-step.
const SUBSTEP_SLACK: f64 = 1e-9;

/// Innovation gate of the vector updates: an update whose normalised innovation squared in
/// the plane orthogonal to ŝ, y₂ᵀS₂⁻¹y₂, exceeds this is rejected (state and covariance
/// untouched). It is χ² with 2 degrees of freedom for a consistent filter, P(NIS > x) =
/// e^(−x/2): 1e-217 at 1000, so a nominal measurement is never rejected even with the model
/// errors the filter's noise does not cover (1000 is a 32σ innovation: 0.09° for a 10″ star
/// with a converged P, 50° for the 1 µT magnetometer at 30 µT). The component along ŝ,
/// (ŝ·y)²/σ² ≈ θ⁴/4σ² for an error θ, is not covered by S (second order) and is left out of
/// the gate: it would refuse good stars while P is large (≈ 700 for a 10″ star at 0.05 rad).
/// The largest NIS of the closed-loop test's default mission is given in the README.
pub const NIS_GATE: f64 = 1000.0;

/// A rate estimate above this is not trusted [rad/s]: 14 times the largest tip-off of
/// MISSION.md; beyond it one 0.1 s sub-step turns more than 0.2 rad and neither the RK4 step
/// nor the linearised covariance holds.
pub const MAX_RATE_RAD_S: f64 = 2.0;

/// Relative asymmetry of P tolerated by [`Mekf::health`]: |P_ij − P_ji| ≤ this √(P_ii P_jj)
/// (P is exactly symmetric by construction; the tolerance is for restored states).
pub const SYMMETRY_TOL: f64 = 1e-9;

/// What [`Mekf::update_vector_gated`] did with a measurement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VectorUpdate {
    /// Taken, with its normalised innovation squared yᵀS⁻¹y (as [`Mekf::update_vector`]).
    Applied(f64),
    /// Refused by the innovation gate, with the in-plane NIS y₂ᵀS₂⁻¹y₂ it tested (or NaN),
    /// state untouched.
    Rejected(f64),
    /// Not usable (filter not initialised, non-finite input, singular S), state untouched.
    Skipped,
}

/// Correlation time given to the angular-acceleration error of an inaccurate inertia: the
/// star tracker's update interval (5 Hz) [s].
pub const INERTIA_NOISE_TIME_S: f64 = 0.2;

/// Spectral density [rad²/s³] added to `mekf_q_rate` for an inertia known to a relative 1σ
/// `sigma`: the error δJ makes an angular-acceleration error of order J⁻¹(ω × δJ ω) ~ σ‖ω‖²,
/// nearly constant over a star update; treated as white noise it needs q = (σ‖ω‖²)² τ to grow
/// the rate error as much over τ = [`INERTIA_NOISE_TIME_S`]. At 0.1 rad/s and σ = 0.05 it is
/// 5e-8 (against `mekf_q_rate` 1e-13); below 1e-3 rad/s (pointing) under 5e-16.
#[inline]
fn inertia_rate_noise(sigma: f64, w: &Vector3<f64>) -> f64 {
    let a = sigma * w.norm_squared();
    a * a * INERTIA_NOISE_TIME_S
}

/// ⌈h / MAX_SUBSTEP_S⌉ (at least 1, with `SUBSTEP_SLACK`): the number of equal propagation
/// sub-steps over `h` seconds.
fn substep_count(h: f64) -> usize {
    (h / MAX_SUBSTEP_S * (1.0 - SUBSTEP_SLACK)).ceil().max(1.0) as usize
}

/// What the filter knows about the torques over one propagation interval.
#[derive(Clone, Copy, Debug)]
pub struct DynamicsInput<'a> {
    pub inertia: &'a Matrix3<f64>,
    pub inertia_inv: &'a Matrix3<f64>,
    /// Relative 1σ of the inertia knowledge (`mekf_inertia_sigma`): adds the rate-dependent
    /// process noise of [`inertia_rate_noise`] to `mekf_q_rate`.
    pub inertia_rel_sigma: f64,
    /// Commanded dipole, held over the interval [A m²].
    pub m_cmd_b_am2: Vector3<f64>,
    /// Field in N used for the magnetic torque (the last measurement rotated with A_ref) [T].
    pub b_n_hold_t: Vector3<f64>,
    /// Wheel torque ḣ commanded (after the onboard limits), the body feels −ḣ ẑ [N m].
    pub rw_torque_nm: f64,
    /// Wheel momentum at the start of the interval [N m s].
    pub h_rw0_nms: f64,
    /// Position for the gravity-gradient torque, or None to leave it out [m].
    pub r_n_m: Option<Vector3<f64>>,
}

/// The filter state: reference quaternion, rate and error covariance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mekf {
    pub q_bn: Quat,
    pub omega_bn_b: Vector3<f64>,
    pub p: Matrix6<f64>,
    pub initialised: bool,
}

impl Default for Mekf {
    fn default() -> Self {
        Mekf { q_bn: Quat::identity(), omega_bn_b: Vector3::zeros(), p: Matrix6::identity(), initialised: false }
    }
}

fn q_dot(q: &Vector4<f64>, w: &Vector3<f64>) -> Vector4<f64> {
    0.5 * Quat::from_parts(*w, 0.0).mul(&Quat(*q)).0
}

/// A 6×6 matrix as rows (row-major), for the hand-written covariance arithmetic.
type M6 = [[f64; 6]; 6];
/// A 3×3 matrix as rows.
type M3 = [[f64; 3]; 3];

/// P (symmetric) as rows: its storage is an array of columns, and the columns of a symmetric
/// matrix are its rows.
#[inline(always)]
fn rows_of_symmetric(p: &Matrix6<f64>) -> &M6 {
    &p.data.0
}

/// The symmetric matrix whose upper triangle is that of `u` (rows).
#[inline(always)]
fn symmetric_from_upper(u: &M6) -> Matrix6<f64> {
    let mut out = [[0.0f64; 6]; 6];
    for i in 0..6 {
        for j in i..6 {
            out[i][j] = u[i][j];
            out[j][i] = u[i][j];
        }
    }
    // symmetric: rows and columns coincide
    Matrix6::from_data(nalgebra::ArrayStorage(out))
}

#[inline(always)]
fn m3(a: &Matrix3<f64>) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[(i, j)]))
}

#[inline(always)]
fn mul3(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for k in 0..3 {
            let aik = a[i][k];
            for j in 0..3 {
                c[i][j] += aik * b[k][j];
            }
        }
    }
    c
}

/// The position terms of the gravity-gradient model, fixed over one propagation interval:
/// r̂_N and 3μ/r³.
#[derive(Clone, Copy, Debug)]
struct GravityGradient {
    r_hat_n: Vector3<f64>,
    k: f64,
}

impl GravityGradient {
    fn of(r_n_m: Option<Vector3<f64>>) -> Option<GravityGradient> {
        r_n_m.map(|r_n| {
            let r = r_n.norm();
            GravityGradient { r_hat_n: r_n / r, k: 3.0 * MU_EARTH_M3_S2 / (r * r * r) }
        })
    }
}

/// Φ P Φᵀ + Q_d with Q_d = [[q_aa I, q_aw I], [q_aw I, q_ww I]], P symmetric: M = Φ P, then the
/// upper triangle of M Φᵀ, mirrored, so the result is exactly symmetric (the same as the full
/// product followed by ½(P + Pᵀ), to rounding).
#[inline]
fn congruence(phi: &M6, p: &Matrix6<f64>, q_aa: f64, q_aw: f64, q_ww: f64) -> Matrix6<f64> {
    let p = rows_of_symmetric(p);
    let mut m = [[0.0f64; 6]; 6];
    for i in 0..6 {
        for k in 0..6 {
            let f = phi[i][k];
            for j in 0..6 {
                m[i][j] += f * p[k][j];
            }
        }
    }
    let mut u = [[0.0f64; 6]; 6];
    for i in 0..6 {
        for j in i..6 {
            let mut x = 0.0;
            for k in 0..6 {
                x += m[i][k] * phi[j][k];
            }
            u[i][j] = x;
        }
    }
    for i in 0..3 {
        u[i][i] += q_aa;
        u[i][i + 3] += q_aw;
        u[i + 3][i + 3] += q_ww;
    }
    symmetric_from_upper(&u)
}

/// A(q) x for the quaternion `q` as [`Quat::to_dcm`] forms A (not necessarily unit: the RK4
/// stages), without forming the matrix: (s² − ‖v‖²) x − 2s (v × x) + 2 (v·x) v.
#[inline(always)]
fn rotate(q: &Vector4<f64>, x: &Vector3<f64>) -> Vector3<f64> {
    let v = Vector3::new(q[0], q[1], q[2]);
    let s = q[3];
    (s * s - v.norm_squared()) * x - (2.0 * s) * v.cross(x) + (2.0 * v.dot(x)) * v
}

/// An orthogonal pair (t₁, t₂) spanning the plane orthogonal to `u` (≠ 0): t₁ = a × u with a
/// the coordinate axis least aligned with `u`, t₂ = u × t₁ (not normalised: ‖t₁‖² ≥ ⅔‖u‖²).
#[inline]
fn tangent_pair(u: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = least_aligned_axis(u);
    let t1 = helper.cross(u);
    let t2 = u.cross(&t1);
    (t1, t2)
}

/// A 6×2 matrix as rows: P Hᵀ, the gain K and (L P)_·α H_αᵀ of the 2-D vector update.
type M62 = [[f64; 2]; 6];

/// The vector measurement in the plane orthogonal to ŝ, through the orthogonal, not normalised,
/// pair t₁ = a × ŝ, t₂ = ŝ × t₁ (a the axis least aligned with ŝ): with T = D E (E orthonormal
/// rows, D = diag(‖t₁‖, ‖t₂‖)) the measurement T y, H' = T[ŝ×], R' = σ² D² gives K' = K₂ D⁻¹, so
/// K'H', K'R'K'ᵀ, K' T y and the NIS are those of the orthonormal plane: no square root needed.
struct PlaneMeasurement {
    /// Rows of the 2-D H (attitude part; the rate part is zero): h_k = t_kᵀ[ŝ×] = (t_k × ŝ)ᵀ.
    h: [Vector3<f64>; 2],
    /// The innovation in the plane, (t₁·y, t₂·y).
    y2: [f64; 2],
    /// The diagonal of R' = σ² D².
    rk: [f64; 2],
    /// The innovation along ŝ, which changes neither K, nor δx, nor P (only the NIS).
    y3: f64,
}

impl PlaneMeasurement {
    /// For the prediction `s_hat` (≠ 0), the innovation `y` and the variance `r` = σ².
    #[inline]
    fn of(s_hat: &Vector3<f64>, y: &Vector3<f64>, r: f64) -> PlaneMeasurement {
        let (t1, t2) = tangent_pair(s_hat);
        PlaneMeasurement {
            h: [t1.cross(s_hat), t2.cross(s_hat)],
            y2: [t1.dot(y), t2.dot(y)],
            rk: [r * t1.norm_squared(), r * t2.norm_squared()],
            y3: s_hat.dot(y),
        }
    }
}

/// U = P Hᵀ (6×2) for P symmetric (rows) and the two attitude rows `h` of H.
#[inline]
fn p_ht(p: &M6, h: &[Vector3<f64>; 2]) -> M62 {
    let mut uu = [[0.0f64; 2]; 6];
    for (i, row) in uu.iter_mut().enumerate() {
        for (k, hk) in h.iter().enumerate() {
            row[k] = p[i][0] * hk.x + p[i][1] * hk.y + p[i][2] * hk.z;
        }
    }
    uu
}

/// The 2×2 innovation covariance S = H P Hᵀ + R' (symmetric: its off-diagonal the mean of the
/// two products).
struct Innovation2 {
    s00: f64,
    s01: f64,
    s11: f64,
}

impl Innovation2 {
    /// From H's rows `h`, U = P Hᵀ and the diagonal `rk` of R'.
    #[inline]
    fn of(h: &[Vector3<f64>; 2], uu: &M62, rk: &[f64; 2]) -> Innovation2 {
        let s00 = h[0].x * uu[0][0] + h[0].y * uu[1][0] + h[0].z * uu[2][0] + rk[0];
        let s11 = h[1].x * uu[0][1] + h[1].y * uu[1][1] + h[1].z * uu[2][1] + rk[1];
        let s01 = 0.5
            * (h[0].x * uu[0][1]
                + h[0].y * uu[1][1]
                + h[0].z * uu[2][1]
                + h[1].x * uu[0][0]
                + h[1].y * uu[1][0]
                + h[1].z * uu[2][0]);
        Innovation2 { s00, s01, s11 }
    }

    /// y₂ᵀ S⁻¹ y₂, with S⁻¹ = adj S / det (`inv_det` = 1/det).
    #[inline]
    fn nis(&self, inv_det: f64, y2: &[f64; 2]) -> f64 {
        let inv = [[self.s11 * inv_det, -self.s01 * inv_det], [-self.s01 * inv_det, self.s00 * inv_det]];
        y2[0] * (inv[0][0] * y2[0] + inv[0][1] * y2[1]) + y2[1] * (inv[1][0] * y2[0] + inv[1][1] * y2[1])
    }
}

/// K = U S⁻¹ = (U adj S) / det (6×2; the products need not wait for the division) and the
/// correction δx = K y₂.
#[inline]
fn gain_and_correction(uu: &M62, s: &Innovation2, inv_det: f64, y2: &[f64; 2]) -> (M62, SMatrix<f64, 6, 1>) {
    let mut kk = [[0.0f64; 2]; 6];
    let mut dx = SMatrix::<f64, 6, 1>::zeros();
    for i in 0..6 {
        kk[i][0] = (uu[i][0] * s.s11 - uu[i][1] * s.s01) * inv_det;
        kk[i][1] = (uu[i][1] * s.s00 - uu[i][0] * s.s01) * inv_det;
        dx[i] = kk[i][0] * y2[0] + kk[i][1] * y2[1];
    }
    (kk, dx)
}

/// Joseph form P ← (I − KH) P (I − KH)ᵀ + K R Kᵀ, with KH = [K H_α, 0] (the rate part of H is
/// zero), P symmetric (rows) and U = P Hᵀ:
///   L P = (I − KH) P = P − K (H P) = P − K Uᵀ,
///   (L P) Lᵀ = L P − ((L P)_·α H_αᵀ) Kᵀ = L P − W Kᵀ,  W = (L P)_·α H_αᵀ (6×2),
///   + K R Kᵀ (R diagonal); the upper triangle, mirrored. None if an element is not finite.
#[inline]
fn joseph_update(p: &M6, uu: &M62, kk: &M62, h: &[Vector3<f64>; 2], rk: &[f64; 2]) -> Option<Matrix6<f64>> {
    let mut lp = [[0.0f64; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            lp[i][j] = p[i][j] - (kk[i][0] * uu[j][0] + kk[i][1] * uu[j][1]);
        }
    }
    let mut ww = [[0.0f64; 2]; 6];
    for i in 0..6 {
        for k in 0..2 {
            ww[i][k] = lp[i][0] * h[k].x + lp[i][1] * h[k].y + lp[i][2] * h[k].z;
        }
    }
    let mut u = [[0.0f64; 6]; 6];
    let mut finite = true;
    for i in 0..6 {
        for j in i..6 {
            let x = lp[i][j] - (ww[i][0] * kk[j][0] + ww[i][1] * kk[j][1])
                + (rk[0] * kk[i][0] * kk[j][0] + rk[1] * kk[i][1] * kk[j][1]);
            finite &= x.is_finite();
            u[i][j] = x;
        }
    }
    if !finite {
        return None;
    }
    Some(symmetric_from_upper(&u))
}

impl Mekf {
    /// Starts the filter at `q_bn`, `omega` with P₀ = diag(σ_α² I, σ_ω² I).
    pub fn initialise(&mut self, q_bn: Quat, omega: Vector3<f64>, p0_att_rad: f64, p0_rate_rad_s: f64) {
        self.q_bn = q_bn.normalized();
        self.omega_bn_b = omega;
        let mut p = Matrix6::zeros();
        for i in 0..3 {
            p[(i, i)] = p0_att_rad * p0_att_rad;
            p[(i + 3, i + 3)] = p0_rate_rad_s * p0_rate_rad_s;
        }
        self.p = p;
        self.initialised = true;
    }

    pub fn a_bn(&self) -> Matrix3<f64> {
        self.q_bn.to_dcm()
    }

    /// 3√(tr P_αα) [rad].
    pub fn att_3sigma_rad(&self) -> f64 {
        3.0 * (self.p[(0, 0)] + self.p[(1, 1)] + self.p[(2, 2)]).max(0.0).sqrt()
    }

    /// 3√(tr P_ωω) [rad/s].
    pub fn rate_3sigma_rad_s(&self) -> f64 {
        3.0 * (self.p[(3, 3)] + self.p[(4, 4)] + self.p[(5, 5)]).max(0.0).sqrt()
    }

    #[inline]
    fn omega_dot(
        inp: &DynamicsInput,
        gg: &Option<GravityGradient>,
        q: &Vector4<f64>,
        w: &Vector3<f64>,
        h_rw: f64,
    ) -> Vector3<f64> {
        let mut tau = inp.m_cmd_b_am2.cross(&rotate(q, &inp.b_n_hold_t));
        if let Some(g) = gg {
            let r_b = rotate(q, &g.r_hat_n);
            tau += g.k * r_b.cross(&(inp.inertia * r_b));
        }
        let z = Vector3::z();
        let h_tot = inp.inertia * w + h_rw * z;
        inp.inertia_inv * (tau - w.cross(&h_tot) - inp.rw_torque_nm * z)
    }

    /// Φ = I + FΔ + (FΔ)²/2 for F = [[A, I], [C, D]] (module documentation: A = −[ω×],
    /// C = F_ωα, D = F_ωω), from F² = [[A² + C, A + D], [CA + DC, C + D²]].
    fn phi(inp: &DynamicsInput, gg: &Option<GravityGradient>, q: &Quat, w: &Vector3<f64>, h_rw: f64, dt: f64) -> M6 {
        let j = inp.inertia;
        let a = m3(&-skew(w));
        let h_tot = j * w + h_rw * Vector3::z();
        let d = m3(&(inp.inertia_inv * (skew(&h_tot) - skew(w) * j)));
        let c = match gg {
            Some(g) => {
                let rb = rotate(&q.0, &g.r_hat_n);
                Some(m3(&(inp.inertia_inv * (g.k * (skew(&rb) * j - skew(&(j * rb))) * skew(&rb)))))
            }
            None => None,
        };
        let h2 = 0.5 * dt * dt;
        let a2 = mul3(&a, &a);
        let d2 = mul3(&d, &d);
        let (ca, dc) = match &c {
            Some(c) => (mul3(c, &a), mul3(&d, c)),
            None => ([[0.0; 3]; 3], [[0.0; 3]; 3]),
        };
        let c = c.unwrap_or([[0.0; 3]; 3]);
        let mut phi = [[0.0f64; 6]; 6];
        for r in 0..3 {
            for k in 0..3 {
                let id = if r == k { 1.0 } else { 0.0 };
                phi[r][k] = id + a[r][k] * dt + (a2[r][k] + c[r][k]) * h2;
                phi[r][k + 3] = id * dt + (a[r][k] + d[r][k]) * h2;
                phi[r + 3][k] = c[r][k] * dt + (ca[r][k] + dc[r][k]) * h2;
                phi[r + 3][k + 3] = id + d[r][k] * dt + (c[r][k] + d2[r][k]) * h2;
            }
        }
        phi
    }

    /// Propagates reference and covariance over `h` seconds (any h > 0; RK4 on (q, ω) on
    /// ⌈h/0.1 s⌉ equal sub-steps).
    pub fn propagate(&mut self, inp: &DynamicsInput, h: f64, q_att: f64, q_rate: f64) {
        if !self.initialised || !(h > 0.0) || !h.is_finite() {
            return;
        }
        let n = substep_count(h);
        let dt = h / n as f64;
        let gg = GravityGradient::of(inp.r_n_m);
        let h_at = |t: f64| inp.h_rw0_nms + inp.rw_torque_nm * t;
        let mut q = self.q_bn.0;
        let mut w = self.omega_bn_b;
        for k in 0..n {
            let t0 = k as f64 * dt;
            let q_w = q_rate + inertia_rate_noise(inp.inertia_rel_sigma, &w);
            let q_aa = q_att * dt + q_w * dt * dt * dt / 3.0;
            let q_aw = 0.5 * q_w * dt * dt;
            let q_ww = q_w * dt;
            // covariance with the linearisation at the start of the sub-step
            let phi = Self::phi(inp, &gg, &Quat(q), &w, h_at(t0), dt);
            self.p = congruence(&phi, &self.p, q_aa, q_aw, q_ww);
            (q, w) = Self::rk4_substep(inp, &gg, &q, &w, t0, dt);
        }
        self.q_bn = Quat(q);
        self.omega_bn_b = w;
    }

    /// One RK4 step of (q, ω) from `t0` (since the start of the interval) by `dt`, then q
    /// normalised.
    #[inline(always)]
    fn rk4_substep(
        inp: &DynamicsInput,
        gg: &Option<GravityGradient>,
        q: &Vector4<f64>,
        w: &Vector3<f64>,
        t0: f64,
        dt: f64,
    ) -> (Vector4<f64>, Vector3<f64>) {
        let h_at = |t: f64| inp.h_rw0_nms + inp.rw_torque_nm * t;
        let (q, w) = (*q, *w);
        let (k1q, k1w) = (q_dot(&q, &w), Self::omega_dot(inp, gg, &q, &w, h_at(t0)));
        let (q2, w2) = (q + 0.5 * dt * k1q, w + 0.5 * dt * k1w);
        let (k2q, k2w) = (q_dot(&q2, &w2), Self::omega_dot(inp, gg, &q2, &w2, h_at(t0 + 0.5 * dt)));
        let (q3, w3) = (q + 0.5 * dt * k2q, w + 0.5 * dt * k2w);
        let (k3q, k3w) = (q_dot(&q3, &w3), Self::omega_dot(inp, gg, &q3, &w3, h_at(t0 + 0.5 * dt)));
        let (q4, w4) = (q + dt * k3q, w + dt * k3w);
        let (k4q, k4w) = (q_dot(&q4, &w4), Self::omega_dot(inp, gg, &q4, &w4, h_at(t0 + dt)));
        let q = q + dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
        let w = w + dt / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
        (q * (1.0 / q.norm()), w)
    }

    /// One vector update: `s_b` measured (unit, body), `v_n` its reference (unit, inertial),
    /// `sigma` its 1σ per axis [rad]. Returns the normalised innovation squared yᵀS⁻¹y, or
    /// None (state untouched) for non-finite input or a singular innovation covariance.
    ///
    /// Computed in the plane orthogonal to ŝ (module documentation): the K, the Joseph-form P
    /// and the δx of the 3-D model, to rounding, with yᵀS⁻¹y = y₂ᵀS₂⁻¹y₂ + (ŝ·y)²/(‖ŝ‖²σ²).
    pub fn update_vector(&mut self, s_b: &Vector3<f64>, v_n: &Vector3<f64>, sigma: f64) -> Option<f64> {
        match self.update(s_b, v_n, sigma, None) {
            VectorUpdate::Applied(nis) => Some(nis),
            VectorUpdate::Rejected(_) | VectorUpdate::Skipped => None,
        }
    }

    /// [`Mekf::update_vector`] behind an innovation gate: a measurement whose in-plane NIS
    /// y₂ᵀS₂⁻¹y₂ exceeds `nis_max` (or is NaN) is rejected before anything changes. The arithmetic of an applied
    /// update is that of `update_vector`, in the same order (the NIS is only computed earlier).
    pub fn update_vector_gated(
        &mut self,
        s_b: &Vector3<f64>,
        v_n: &Vector3<f64>,
        sigma: f64,
        nis_max: f64,
    ) -> VectorUpdate {
        self.update(s_b, v_n, sigma, Some(nis_max))
    }

    fn update(&mut self, s_b: &Vector3<f64>, v_n: &Vector3<f64>, sigma: f64, gate: Option<f64>) -> VectorUpdate {
        use VectorUpdate::{Applied, Rejected, Skipped};
        if !self.initialised {
            return Skipped;
        }
        let s_hat = rotate(&self.q_bn.0, v_n);
        let y = s_b - s_hat;
        if !(y.x.is_finite() && y.y.is_finite() && y.z.is_finite() && sigma > 0.0) {
            return Skipped;
        }
        let passes = |nis: f64| gate.is_none_or(|g| nis <= g);
        let r = sigma * sigma;
        let n2 = s_hat.norm_squared();
        if !(n2 > 0.0) {
            // H = 0: nothing is observed; P and the state stay (up to the reset's renormalisation).
            let nis = y.norm_squared() / r;
            if !passes(nis) {
                return Rejected(nis);
            }
            self.reset(&SMatrix::<f64, 6, 1>::zeros());
            return Applied(nis);
        }
        let m = PlaneMeasurement::of(&s_hat, &y, r);
        let p = rows_of_symmetric(&self.p);
        let uu = p_ht(p, &m.h);
        let s = Innovation2::of(&m.h, &uu, &m.rk);
        let det = s.s00 * s.s11 - s.s01 * s.s01;
        if !(det != 0.0 && det.is_finite()) {
            return Skipped;
        }
        let inv_det = 1.0 / det;
        // the gate tests the in-plane part, which S covers; the along-ŝ part is second order
        // in the error (≈ θ⁴/4σ²) and would refuse good measurements while P is large
        let nis2 = s.nis(inv_det, &m.y2);
        if !passes(nis2) {
            return Rejected(nis2);
        }
        let nis = nis2 + m.y3 * m.y3 / (n2 * r);
        let (kk, dx) = gain_and_correction(&uu, &s, inv_det, &m.y2);
        let Some(p) = joseph_update(p, &uu, &kk, &m.h, &m.rk) else {
            return Skipped;
        };
        self.p = p;
        self.reset(&dx);
        Applied(nis)
    }

    /// Whether the state can be trusted: q and ω finite, ‖ω‖ ≤ [`MAX_RATE_RAD_S`], P finite,
    /// symmetric within [`SYMMETRY_TOL`], with a positive diagonal and a Cholesky factor
    /// (positive definite). Err says what failed. Read-only.
    pub fn health(&self) -> Result<(), String> {
        if !self.q_bn.0.iter().all(|x| x.is_finite()) {
            return Err("attitude not finite".into());
        }
        let w = self.omega_bn_b.norm();
        if !(w <= MAX_RATE_RAD_S) {
            return Err(format!("rate estimate |omega| = {w:e} rad/s, allowed: <= {MAX_RATE_RAD_S} rad/s"));
        }
        let p = &self.p;
        if !p.iter().all(|x| x.is_finite()) {
            return Err("covariance not finite".into());
        }
        if let Some(i) = (0..6).find(|&i| !(p[(i, i)] > 0.0)) {
            return Err(format!("covariance P[{i},{i}] = {:e} not positive", p[(i, i)]));
        }
        for i in 0..6 {
            for j in i + 1..6 {
                if !((p[(i, j)] - p[(j, i)]).abs() <= SYMMETRY_TOL * (p[(i, i)] * p[(j, j)]).sqrt()) {
                    return Err(format!(
                        "covariance not symmetric (P[{i},{j}] = {:e}, P[{j},{i}] = {:e})",
                        p[(i, j)],
                        p[(j, i)]
                    ));
                }
            }
        }
        // a zero pivot gives Some with a zero (or NaN) in the factor's diagonal: refused too
        let factor_ok = nalgebra::Cholesky::new(*p)
            .is_some_and(|c| c.l_dirty().diagonal().iter().all(|d| *d > 0.0 && d.is_finite()));
        if !factor_ok {
            return Err("covariance not positive definite (no Cholesky factor)".into());
        }
        Ok(())
    }

    /// Moves the error state into the reference: q ← δq(δα) ⊗ q, ω ← ω + δω.
    fn reset(&mut self, dx: &SMatrix<f64, 6, 1>) {
        let da = Vector3::new(dx[0], dx[1], dx[2]);
        let dw = Vector3::new(dx[3], dx[4], dx[5]);
        // q ← δq(δα) ⊗ q, δq = [δα/2; 1]/‖·‖, normalised: the product is bilinear, so the
        // normalisation of δq folds into the final one.
        let dq = Quat(Vector4::new(0.5 * da.x, 0.5 * da.y, 0.5 * da.z, 1.0));
        let q = dq.mul(&self.q_bn).0;
        self.q_bn = Quat(q * (1.0 / q.norm()));
        self.omega_bn_b += dw;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use adcs_core::attitude::{dcm_from_rotation_vector, principal_angle};
    use adcs_core::field::{DipoleField, FieldModel};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, StandardNormal};

    fn gauss3(rng: &mut ChaCha8Rng) -> Vector3<f64> {
        Vector3::from_fn(|_, _| StandardNormal.sample(rng))
    }

    use nalgebra::{Matrix3x6, Matrix6x3};

    /// The dense 6×6 formulation of the filter (the textbook form, as first written): Φ from
    /// the full F, P ← ½(P' + P'ᵀ) with P' = Φ P Φᵀ + Q_d, and the 3-D vector update with
    /// H = [[ŝ×], 0] and the Joseph form on 6×6 matrices. The filter must agree with it to
    /// rounding.
    mod dense {
        use super::*;

        fn f_matrix(inp: &DynamicsInput, q: &Quat, w: &Vector3<f64>, h_rw: f64) -> Matrix6<f64> {
            let j = inp.inertia;
            let mut f = Matrix6::zeros();
            f.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-skew(w)));
            f.fixed_view_mut::<3, 3>(0, 3).copy_from(&Matrix3::identity());
            let h_tot = j * w + h_rw * Vector3::z();
            f.fixed_view_mut::<3, 3>(3, 3).copy_from(&(inp.inertia_inv * (skew(&h_tot) - skew(w) * j)));
            if let Some(r_n) = inp.r_n_m {
                let r = r_n.norm();
                let rb = q.to_dcm() * (r_n / r);
                let k = 3.0 * MU_EARTH_M3_S2 / (r * r * r);
                let f_wa = inp.inertia_inv * (k * (skew(&rb) * j - skew(&(j * rb))) * skew(&rb));
                f.fixed_view_mut::<3, 3>(3, 0).copy_from(&f_wa);
            }
            f
        }

        pub fn propagate(m: &mut Mekf, inp: &DynamicsInput, h: f64, q_att: f64, q_rate: f64) {
            let n = substep_count(h);
            let dt = h / n as f64;
            let gg = GravityGradient::of(inp.r_n_m);
            let mut q = m.q_bn.0;
            let mut w = m.omega_bn_b;
            for k in 0..n {
                let t0 = k as f64 * dt;
                let h_at = |t: f64| inp.h_rw0_nms + inp.rw_torque_nm * t;
                let f = f_matrix(inp, &Quat(q), &w, h_at(t0)) * dt;
                let phi = Matrix6::identity() + f + 0.5 * f * f;
                let mut qd = Matrix6::zeros();
                let q_w = q_rate + inertia_rate_noise(inp.inertia_rel_sigma, &w);
                for i in 0..3 {
                    qd[(i, i)] = q_att * dt + q_w * dt * dt * dt / 3.0;
                    qd[(i, i + 3)] = 0.5 * q_w * dt * dt;
                    qd[(i + 3, i)] = 0.5 * q_w * dt * dt;
                    qd[(i + 3, i + 3)] = q_w * dt;
                }
                let p = phi * m.p * phi.transpose() + qd;
                m.p = 0.5 * (p + p.transpose());
                let od = |q: &Vector4<f64>, w: &Vector3<f64>, t: f64| Mekf::omega_dot(inp, &gg, q, w, h_at(t));
                let (k1q, k1w) = (q_dot(&q, &w), od(&q, &w, t0));
                let (q2, w2) = (q + 0.5 * dt * k1q, w + 0.5 * dt * k1w);
                let (k2q, k2w) = (q_dot(&q2, &w2), od(&q2, &w2, t0 + 0.5 * dt));
                let (q3, w3) = (q + 0.5 * dt * k2q, w + 0.5 * dt * k2w);
                let (k3q, k3w) = (q_dot(&q3, &w3), od(&q3, &w3, t0 + 0.5 * dt));
                let (q4, w4) = (q + dt * k3q, w + dt * k3w);
                let (k4q, k4w) = (q_dot(&q4, &w4), od(&q4, &w4, t0 + dt));
                q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
                w += dt / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
                q /= q.norm();
            }
            m.q_bn = Quat(q);
            m.omega_bn_b = w;
        }

        pub fn update_vector(m: &mut Mekf, s_b: &Vector3<f64>, v_n: &Vector3<f64>, sigma: f64) -> Option<f64> {
            let s_hat = m.a_bn() * v_n;
            let y = s_b - s_hat;
            let mut hm = Matrix3x6::zeros();
            hm.fixed_view_mut::<3, 3>(0, 0).copy_from(&skew(&s_hat));
            let r = Matrix3::identity() * (sigma * sigma);
            let s = hm * m.p * hm.transpose() + r;
            let s_inv = s.try_inverse()?;
            let k: Matrix6x3<f64> = m.p * hm.transpose() * s_inv;
            let dx = k * y;
            let ikh = Matrix6::identity() - k * hm;
            let p = ikh * m.p * ikh.transpose() + k * r * k.transpose();
            m.p = 0.5 * (p + p.transpose());
            let da = Vector3::new(dx[0], dx[1], dx[2]);
            m.q_bn = Quat::from_small_angle(&da).mul(&m.q_bn).normalized();
            m.omega_bn_b += Vector3::new(dx[3], dx[4], dx[5]);
            Some(y.dot(&(s_inv * y)))
        }
    }

    /// Truth: the dense textbook formulation above. From the default initial covariance (so the
    /// gains start far from steady state), with gravity gradient, a magnetic torque, a wheel
    /// ramp and a non-diagonal inertia, 300 cycles of propagation (0.1 s) and updates (4 stars
    /// at 5e-5 rad, one field direction at 0.02 rad) give the same quaternion (1e-13), rate
    /// (1e-12 rad/s), covariance (1e-9 of √(P_ii P_jj)) and normalised innovations (1e-9
    /// relative); P stays exactly symmetric. (With a much larger P₀, 0.2 rad, it is the dense
    /// form that loses digits: its 3×3 S = [ŝ×]P[ŝ×]ᵀ + σ²I has a condition number of 1e7 and
    /// its NIS is off by 2e-7, while the plane form agrees to 1e-13 with the NIS evaluated in
    /// exact rational arithmetic from the same inputs.)
    #[test]
    fn structured_filter_equals_dense_formulation() {
        // the GNC's default P₀ (mekf_p0_att, mekf_p0_rate)
        const P0_ATT: f64 = 1e-2;
        const P0_RATE: f64 = 0.2;
        let inertia = Matrix3::new(62.46, 0.3, -0.2, 0.3, 81.04, 0.5, -0.2, 0.5, 62.45);
        let inertia_inv = inertia.try_inverse().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut a = Mekf::default();
        a.initialise(
            Quat::from_dcm(&dcm_from_rotation_vector(&Vector3::new(0.3, -0.2, 1.0))),
            Vector3::new(0.01, -0.02, 0.005),
            P0_ATT,
            P0_RATE,
        );
        let mut b = a.clone();
        let (mut max_nis, mut max_p, mut max_q, mut max_w) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let stars: Vec<Vector3<f64>> = (0..4).map(|_| (Vector3::z() * 3.0 + gauss3(&mut rng)).normalize()).collect();
        for step in 0..300 {
            let t = step as f64 * 0.1;
            let inp = DynamicsInput {
                inertia: &inertia,
                inertia_inv: &inertia_inv,
                inertia_rel_sigma: 0.05,
                m_cmd_b_am2: Vector3::new(3.0, -2.0, 1.0),
                b_n_hold_t: Vector3::new(2e-5, -1e-5, 3e-5),
                rw_torque_nm: 1e-3,
                h_rw0_nms: 0.2 + 1e-4 * t,
                // every third step without the gravity-gradient model (C = 0 in Φ)
                r_n_m: (step % 3 > 0).then(|| Vector3::new(6878e3 * (1e-3 * t).cos(), 6878e3 * (1e-3 * t).sin(), 1e5)),
            };
            a.propagate(&inp, 0.1, 1e-14, 1e-13);
            dense::propagate(&mut b, &inp, 0.1, 1e-14, 1e-13);
            let a_true = dcm_from_rotation_vector(&Vector3::new(0.3 + 0.01 * t, -0.2 - 0.02 * t, 1.0 + 0.005 * t));
            let mut vecs: Vec<(Vector3<f64>, Vector3<f64>, f64)> =
                stars.iter().map(|v| ((a_true * v + gauss3(&mut rng) * 5e-5).normalize(), *v, 5e-5)).collect();
            let bn = Vector3::new(0.3, -0.5, 0.8).normalize();
            vecs.push(((a_true * bn + gauss3(&mut rng) * 0.02).normalize(), bn, 0.02));
            for (s, v, sig) in &vecs {
                let na = a.update_vector(s, v, *sig).unwrap();
                let nb = dense::update_vector(&mut b, s, v, *sig).unwrap();
                max_nis = max_nis.max((na - nb).abs() / nb.abs().max(1.0));
            }
            assert!((a.p - a.p.transpose()).norm() == 0.0);
            let rel = |x: f64, y: f64, scale: f64| (x - y).abs() / scale;
            for i in 0..6 {
                for j in 0..6 {
                    let scale = (b.p[(i, i)] * b.p[(j, j)]).sqrt();
                    max_p = max_p.max(rel(a.p[(i, j)], b.p[(i, j)], scale));
                }
            }
            max_q = max_q.max((a.q_bn.0 - b.q_bn.0).norm());
            max_w = max_w.max((a.omega_bn_b - b.omega_bn_b).norm());
        }
        eprintln!("structured vs dense: NIS {max_nis:.1e}, P {max_p:.1e} rel, q {max_q:.1e}, ω {max_w:.1e} rad/s");
        assert!(max_nis < 1e-9 && max_p < 1e-9 && max_q < 1e-13 && max_w < 1e-12);
    }

    /// Truth: the reset is multiplicative — after an update A(q) stays a rotation and
    /// the small correction δα enters as A ← (I − [δα×]) A.
    #[test]
    fn update_corrects_towards_measurement() {
        let mut f = Mekf::default();
        f.initialise(Quat::identity(), Vector3::zeros(), 0.1, 0.01);
        let v = Vector3::new(1.0, 0.0, 0.0);
        let a_true = dcm_from_rotation_vector(&Vector3::new(0.0, 0.0, 0.02));
        f.update_vector(&(a_true * v), &v, 1e-5).unwrap();
        // first-order update: residual of order θ³/6 = 1.3e-6 for θ = 0.02 rad
        assert!((f.a_bn() * v - a_true * v).norm() < 3e-6);
        assert!(adcs_core::attitude::is_rotation(&f.a_bn(), 1e-12));
        assert!((f.p - f.p.transpose()).norm() == 0.0);
    }

    /// Truth: a torque-free rigid body integrated here independently (RK4 on the DCM
    /// kinematics and Euler's equations, 0.01 s) with the star tracker of MISSION.md
    /// (4 stars inside 30° of +Z_B, 10″ 1σ, 5 Hz) and a 10 Hz magnetometer (1 nT white +
    /// 0.5° misalignment, i.e. mis-modelled, weighted with σ = 1 µT). From a 10° initial error
    /// and ω = 0 the filter converges; after 300 s the 99.73th percentile of the attitude
    /// error is < 0.01° and of the rate error < 1e-5 rad/s (MISSION.md goals).
    #[test]
    fn converges_on_a_known_trajectory() {
        let inertia = Matrix3::from_diagonal(&Vector3::new(62.46, 81.04, 62.45));
        let inertia_inv = inertia.try_inverse().unwrap();
        let field = DipoleField::igrf13_2020(FieldModel::Tilted);
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        // inertial star catalogue: 3000 random directions
        let cat: Vec<Vector3<f64>> = (0..3000).map(|_| gauss3(&mut rng).normalize()).collect();
        let sigma_st = 10.0 * crate::params::ARCSEC;
        let mis = dcm_from_rotation_vector(&Vector3::new(0.5f64.to_radians(), 0.0, 0.0));

        let mut a_true = Matrix3::identity();
        let mut w_true = Vector3::new(1e-3, -2e-3, 1.5e-3);
        let mut f = Mekf::default();
        let a0_err = dcm_from_rotation_vector(&(Vector3::new(1.0, 1.0, -1.0).normalize() * 10f64.to_radians()));
        f.initialise(Quat::from_dcm(&(a0_err * a_true)), Vector3::zeros(), 0.2, 0.01);
        let (h, t_end) = (0.1, 900.0);
        let n_orbit_w = 2.0 * std::f64::consts::PI / 5676.8;
        let mut att_err = vec![];
        let mut rate_err = vec![];
        let mut t = 0.0;
        let mut step = 0usize;
        while t < t_end {
            // truth, RK4 at 0.01 s
            for _ in 0..10 {
                (a_true, w_true) = torque_free_rk4(&a_true, &w_true, &inertia, &inertia_inv, 0.01);
            }
            t += h;
            step += 1;
            let r_n = 6878e3
                * Vector3::new((n_orbit_w * t).cos(), (n_orbit_w * t).sin() * 0.766, (n_orbit_w * t).sin() * 0.643);
            let inp = DynamicsInput {
                inertia: &inertia,
                inertia_inv: &inertia_inv,
                inertia_rel_sigma: 0.05,
                m_cmd_b_am2: Vector3::zeros(),
                b_n_hold_t: Vector3::zeros(),
                rw_torque_nm: 0.0,
                h_rw0_nms: 0.0,
                r_n_m: None,
            };
            f.propagate(&inp, h, 1e-14, 1e-13);
            if step.is_multiple_of(2) {
                let bore = a_true.transpose() * Vector3::z();
                let mut seen: Vec<&Vector3<f64>> =
                    cat.iter().filter(|v| v.dot(&bore) > 30f64.to_radians().cos()).collect();
                seen.truncate(4);
                for v in seen {
                    let s = a_true * v;
                    let e = gauss3(&mut rng) * sigma_st;
                    let s_meas = (s + (e - s * s.dot(&e))).normalize();
                    f.update_vector(&s_meas, v, sigma_st).unwrap();
                }
            }
            let b_n = field.b_n(&r_n, t);
            let b_meas = mis * (a_true * b_n) + gauss3(&mut rng) * 1e-9;
            let sigma_dir = 1e-6 / b_meas.norm();
            f.update_vector(&b_meas.normalize(), &b_n.normalize(), sigma_dir).unwrap();
            if t > 300.0 {
                att_err.push(principal_angle(&f.a_bn(), &a_true).to_degrees());
                rate_err.push((f.omega_bn_b - w_true).norm());
            }
        }
        let p9973 = |v: &[f64]| adcs_core::stats::percentile(v, 0.9973).unwrap();
        let (ae, re) = (p9973(&att_err), p9973(&rate_err));
        eprintln!("MEKF synthetic: attitude error p99.73 = {ae:.2e} deg, rate error p99.73 = {re:.2e} rad/s");
        assert!(ae < 0.01, "attitude error {ae} deg");
        assert!(re < 1e-5, "rate error {re} rad/s");
    }

    /// One RK4 step of the torque-free rigid body, DCM kinematics dA/dt = −[ω×]A and Euler's
    /// equations J ω̇ = −ω × Jω: the independent truth of the tests below.
    fn torque_free_rk4(
        a: &Matrix3<f64>,
        w: &Vector3<f64>,
        inertia: &Matrix3<f64>,
        inertia_inv: &Matrix3<f64>,
        dt: f64,
    ) -> (Matrix3<f64>, Vector3<f64>) {
        let wd = |w: &Vector3<f64>| inertia_inv * (-w.cross(&(inertia * w)));
        let ad = |a: &Matrix3<f64>, w: &Vector3<f64>| -skew(w) * a;
        let (k1a, k1w) = (ad(a, w), wd(w));
        let (a2, w2) = (a + 0.5 * dt * k1a, w + 0.5 * dt * k1w);
        let (k2a, k2w) = (ad(&a2, &w2), wd(&w2));
        let (a3, w3) = (a + 0.5 * dt * k2a, w + 0.5 * dt * k2w);
        let (k3a, k3w) = (ad(&a3, &w3), wd(&w3));
        let (a4, w4) = (a + dt * k3a, w + dt * k3w);
        let (k4a, k4w) = (ad(&a4, &w4), wd(&w4));
        (a + dt / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a), w + dt / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w))
    }

    /// Largest attitude error [rad] and rate error [rad/s] of a filter that knows the nominal
    /// inertia diag(62.46, 81.04, 62.45) while the body tumbles at 0.105 rad/s with the
    /// inertia of campaign run 841 (+6.8 %, −8.9 %, −4.8 %), torque-free, integrated here at
    /// 0.01 s; star updates as in MISSION.md (4 stars near +Z_B, 10″, 5 Hz), from 20 s to 300 s.
    fn tumble_with_wrong_inertia(inertia_rel_sigma: f64) -> (f64, f64) {
        let j_nom = Matrix3::from_diagonal(&Vector3::new(62.46, 81.04, 62.45));
        let j_nom_inv = j_nom.try_inverse().unwrap();
        let j_true = Matrix3::from_diagonal(&Vector3::new(66.71, 73.80, 59.45));
        let j_true_inv = j_true.try_inverse().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(841);
        let cat: Vec<Vector3<f64>> = (0..3000).map(|_| gauss3(&mut rng).normalize()).collect();
        let sigma_st = 10.0 * crate::params::ARCSEC;
        let (mut a_true, mut w_true) = (Matrix3::identity(), Vector3::new(-0.049, 0.088, -0.029));
        let mut f = Mekf::default();
        // started as the GNC starts it: from the stars' attitude, rate 0, the default P₀
        f.initialise(Quat::from_dcm(&a_true), Vector3::zeros(), 1e-2, 0.2);
        let (mut worst_att, mut worst_rate) = (0.0f64, 0.0f64);
        for step in 1..=3000_u32 {
            for _ in 0..10 {
                (a_true, w_true) = torque_free_rk4(&a_true, &w_true, &j_true, &j_true_inv, 0.01);
            }
            let inp = DynamicsInput {
                inertia: &j_nom,
                inertia_inv: &j_nom_inv,
                inertia_rel_sigma,
                m_cmd_b_am2: Vector3::zeros(),
                b_n_hold_t: Vector3::zeros(),
                rw_torque_nm: 0.0,
                h_rw0_nms: 0.0,
                r_n_m: None,
            };
            f.propagate(&inp, 0.1, 1e-14, 1e-13);
            if step.is_multiple_of(2) {
                let bore = a_true.transpose() * Vector3::z();
                for v in cat.iter().filter(|v| v.dot(&bore) > 30f64.to_radians().cos()).take(4) {
                    let s = a_true * v;
                    let e = gauss3(&mut rng) * sigma_st;
                    f.update_vector(&(s + (e - s * s.dot(&e))).normalize(), v, sigma_st).unwrap();
                }
            }
            if step >= 200 {
                worst_att = worst_att.max(principal_angle(&f.a_bn(), &a_true));
                worst_rate = worst_rate.max((f.omega_bn_b - w_true).norm());
            }
        }
        (worst_att, worst_rate)
    }

    /// Truth: an independent torque-free integration with the true (dispersed) inertia. With
    /// the inertia noise of `mekf_inertia_sigma` = 0.05 the filter follows a 0.105 rad/s
    /// tumble whose J it knows 9 % wrong: attitude error < 0.05° (the GNC re-initialises above
    /// `mekf_reinit_angle`, 2.9°) and rate error < 2e-3 rad/s (2 % of the rate) from 20 s on. Without it
    /// (σ = 0, only `mekf_q_rate` = 1e-13) the same filter is overconfident and drifts past
    /// the re-initialisation angle (what campaign run 841 did 49 times in its first 2500 s).
    #[test]
    fn tracks_a_tumble_with_a_wrong_inertia() {
        let (att, rate) = tumble_with_wrong_inertia(0.05);
        eprintln!(
            "tumble, sigma_J = 0.05: attitude error max {:.2e} deg, rate error max {rate:.2e} rad/s",
            att.to_degrees()
        );
        assert!(att.to_degrees() < 0.05 && rate < 2e-3, "{att} rad, {rate} rad/s");
        let (att0, rate0) = tumble_with_wrong_inertia(0.0);
        eprintln!(
            "tumble, sigma_J = 0: attitude error max {:.2e} deg, rate error max {rate0:.2e} rad/s",
            att0.to_degrees()
        );
        assert!(att0 > 0.05, "without the inertia noise the filter should drift: {att0} rad");
    }
}
