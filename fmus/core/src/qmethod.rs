//! Davenport's q-method for Wahba's problem (one implementation for the GNC and the star tracker's
//! quaternion output) (Markley & Crassidis §5.3, "Davenport's q method"),
//! and its theoretical error covariance (M&C §5.5, the QUEST measurement model of Shuster).
//!
//! Minimises L(A) = ½ Σ aᵢ ‖sᵢ − A vᵢ‖² with aᵢ = 1/σᵢ², sᵢ body vectors, vᵢ inertial vectors.
//! With B = Σ aᵢ sᵢ vᵢᵀ, S = B + Bᵀ, z = Σ aᵢ sᵢ × vᵢ, σ = tr B, Davenport's matrix is
//! K = [[S − σI, z], [zᵀ, σ]] and the optimal quaternion (scalar-last, the adcs_core
//! convention, A(q) = A_BN) is its eigenvector of the largest eigenvalue.
//! The error δα defined by A_true = (I − [δα×]) A_est has, to first order,
//! covariance P = (Σ aᵢ (I − sᵢ sᵢᵀ))⁻¹ in body axes.
//!
//! **The eigen-pair** is computed directly rather than by a general symmetric eigensolver:
//! λ_max by Newton's method on the characteristic polynomial of K (Shuster's form,
//! det(λI − K) = λ⁴ − (a + b)λ² − cλ + (ab + cσ − d), a = σ² − κ, b = σ² + zᵀz,
//! c = Δ + zᵀSz, d = zᵀS²z, κ = tr adj S, Δ = det S) from λ₀ = Σ aᵢ ≥ λ_max, and the
//! eigenvector as the largest column of adj(K − λ_max I), which for a simple eigenvalue is
//! proportional to q qᵀ (no singularity at any attitude). It is the same eigenvector, to
//! rounding, as the full decomposition, which remains the fallback when the iteration does not
//! settle (a test compares both).

use crate::quaternion::Quat;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use serde::{Deserialize, Serialize};

/// Pairs of vectors closer than this (sine of the angle) do not count as non-parallel.
pub const MIN_SEPARATION_SIN: f64 = 1e-3;

/// A q-method solution.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct QmSolution {
    /// Optimal attitude quaternion (scalar-last, q₄ ≥ 0).
    pub q_bn: Quat,
    /// Its DCM A_BN.
    pub a_bn: Matrix3<f64>,
    /// Theoretical covariance of δα, body axes [rad²].
    pub cov_b_rad2: Matrix3<f64>,
    /// Wahba loss at the optimum, λ₀ − λ_max with λ₀ = Σ aᵢ (dimensionless χ²/2).
    pub loss: f64,
}

/// Solves Wahba's problem from `n` pairs (body `s_b[i]`, inertial `v_n[i]`), weights
/// `w[i]` (1/σᵢ²). Vectors are normalised here. Returns `None` with fewer than two valid
/// pairs, when all body (or inertial) vectors are parallel, or on non-finite input.
pub fn solve(s_b: &[Vector3<f64>], v_n: &[Vector3<f64>], w: &[f64]) -> Option<QmSolution> {
    let d = davenport::<true, true>(s_b, v_n, w)?;
    let cov = d.info.try_inverse()?;
    Some(QmSolution {
        q_bn: d.q,
        a_bn: d.q.to_dcm(),
        cov_b_rad2: 0.5 * (cov + cov.transpose()),
        loss: d.lambda0 - d.lambda_max,
    })
}

/// The optimal quaternion of [`solve`] alone, without the covariance, the DCM and the loss, for
/// vectors that are **unit already** (they are not normalised again; a zero or non-finite one
/// is still refused): the star tracker's `st_q`. For unit vectors the same quaternion as
/// [`solve`]'s to rounding (1e-12: the eigenvector amplifies the 1e-16 of the vectors), `None` in the same cases.
pub fn solve_quaternion(s_b: &[Vector3<f64>], v_n: &[Vector3<f64>], w: &[f64]) -> Option<Quat> {
    davenport::<false, false>(s_b, v_n, w).map(|d| d.q)
}

/// What [`solve`] and [`solve_quaternion`] share: the quaternion, λ₀, λ_max and (when `INFO`)
/// the information matrix Σ aᵢ (I − sᵢ sᵢᵀ); the vectors normalised when `NORMALISE`.
struct Davenport {
    q: Quat,
    lambda0: f64,
    lambda_max: f64,
    info: Matrix3<f64>,
}

#[inline(always)]
fn davenport<const INFO: bool, const NORMALISE: bool>(
    s_b: &[Vector3<f64>],
    v_n: &[Vector3<f64>],
    w: &[f64],
) -> Option<Davenport> {
    let n = s_b.len().min(v_n.len()).min(w.len());
    if n < 2 {
        return None;
    }
    let mut b = Matrix3::zeros();
    let mut z = Vector3::zeros();
    let mut info = Matrix3::zeros();
    let mut lambda0 = 0.0;
    let min_sep2 = MIN_SEPARATION_SIN * MIN_SEPARATION_SIN;
    let mut best_sep_b: f64 = 0.0;
    let mut best_sep_n: f64 = 0.0;
    // the normalised vectors so far (up to 4 on the stack; more are normalised again)
    let mut unit_b = [Vector3::zeros(); 4];
    let mut unit_n = [Vector3::zeros(); 4];
    for i in 0..n {
        let (si, vi, wi) = (s_b[i], v_n[i], w[i]);
        if !(wi.is_finite() && wi > 0.0) {
            return None;
        }
        let (ns, nv) = if NORMALISE { (si.norm(), vi.norm()) } else { (si.norm_squared(), vi.norm_squared()) };
        if !(ns.is_finite() && nv.is_finite() && ns > 0.0 && nv > 0.0) {
            return None;
        }
        let (si, vi) = if NORMALISE { (si / ns, vi / nv) } else { (si, vi) };
        for j in 0..i {
            // the separations only decide `≥ the limit`: once both are, the other pairs change nothing
            if best_sep_b >= min_sep2 && best_sep_n >= min_sep2 {
                break;
            }
            let (sj, vj) = if j < 4 {
                (unit_b[j], unit_n[j])
            } else if NORMALISE {
                (s_b[j] / s_b[j].norm(), v_n[j] / v_n[j].norm())
            } else {
                (s_b[j], v_n[j])
            };
            // squared sines (compared with the squared limit below: no square roots)
            best_sep_b = best_sep_b.max(si.cross(&sj).norm_squared());
            best_sep_n = best_sep_n.max(vi.cross(&vj).norm_squared());
        }
        if i < 4 {
            unit_b[i] = si;
            unit_n[i] = vi;
        }
        b += wi * si * vi.transpose();
        z += wi * si.cross(&vi);
        if INFO {
            info += wi * (Matrix3::identity() - si * si.transpose());
        }
        lambda0 += wi;
    }
    if best_sep_b < min_sep2 || best_sep_n < min_sep2 {
        return None;
    }
    let sigma = b.trace();
    let s = b + b.transpose();
    let mut k = Matrix4::zeros();
    k.fixed_view_mut::<3, 3>(0, 0).copy_from(&(s - sigma * Matrix3::identity()));
    k.fixed_view_mut::<3, 1>(0, 3).copy_from(&z);
    k.fixed_view_mut::<1, 3>(3, 0).copy_from(&z.transpose());
    k[(3, 3)] = sigma;
    let (v, lambda_max) = match largest_eigenpair(&k, &s, sigma, &z, lambda0) {
        Some(pair) => pair,
        None => largest_eigenpair_by_decomposition(&k),
    };
    if !v.iter().all(|x| x.is_finite()) {
        return None;
    }
    let mut q = Quat(v).normalized();
    if q.scalar() < 0.0 {
        q = Quat(-q.0);
    }
    Some(Davenport { q, lambda0, lambda_max, info })
}

/// The eigenvector (any norm, any sign) and eigenvalue of the largest eigenvalue of `k` by a
/// full symmetric eigen-decomposition.
fn largest_eigenpair_by_decomposition(k: &Matrix4<f64>) -> (Vector4<f64>, f64) {
    let eig = k.symmetric_eigen();
    let (i_max, lambda_max) =
        eig.eigenvalues
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |acc, (i, &l)| if l > acc.1 { (i, l) } else { acc });
    (eig.eigenvectors.column(i_max).into(), lambda_max)
}

/// Determinant of the 3×3 submatrix of `m` on `rows` × `cols`.
#[inline(always)]
fn minor3(m: &Matrix4<f64>, rows: [usize; 3], cols: [usize; 3]) -> f64 {
    let a = |i: usize, j: usize| m[(rows[i], cols[j])];
    a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) - a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0))
        + a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0))
}

/// The indices 0..4 other than `j`.
#[inline(always)]
fn others(j: usize) -> [usize; 3] {
    match j {
        0 => [1, 2, 3],
        1 => [0, 2, 3],
        2 => [0, 1, 3],
        _ => [0, 1, 2],
    }
}

/// The largest eigenvalue of Davenport's K = [[S − σI, z], [zᵀ, σ]] by Newton's method on its
/// characteristic polynomial from λ₀ (an upper bound), and its eigenvector as the largest
/// column of adj(K − λI) (module documentation). None when the iteration does not settle or
/// the adjugate vanishes (a multiple eigenvalue); the caller then decomposes K.
fn largest_eigenpair(
    k: &Matrix4<f64>,
    s: &Matrix3<f64>,
    sigma: f64,
    z: &Vector3<f64>,
    lambda0: f64,
) -> Option<(Vector4<f64>, f64)> {
    let kappa = s[(1, 1)] * s[(2, 2)] - s[(1, 2)] * s[(2, 1)] + s[(0, 0)] * s[(2, 2)] - s[(0, 2)] * s[(2, 0)]
        + s[(0, 0)] * s[(1, 1)]
        - s[(0, 1)] * s[(1, 0)];
    let delta = s.determinant();
    let sz = s * z;
    let a = sigma * sigma - kappa;
    let b = sigma * sigma + z.dot(z);
    let c = delta + z.dot(&sz);
    let d = z.dot(&(s * sz));
    let e = a * b + c * sigma - d;
    let ab = a + b;
    let mut lambda = lambda0;
    let mut settled = false;
    for _ in 0..30 {
        let l2 = lambda * lambda;
        let f = (l2 - ab) * l2 - c * lambda + e;
        let fp = (4.0 * l2 - 2.0 * ab) * lambda - c;
        if !(fp > 0.0 && f.is_finite()) {
            return None;
        }
        let step = f / fp;
        lambda -= step;
        if step.abs() <= 1e-14 * lambda0.abs() {
            settled = true;
            break;
        }
    }
    if !settled {
        return None;
    }
    let mut m = *k;
    for i in 0..4 {
        m[(i, i)] -= lambda;
    }
    // adj(M) is symmetric (M is); its diagonal holds the principal 3×3 minors
    let diag: [f64; 4] = std::array::from_fn(|j| minor3(&m, others(j), others(j)));
    let (j, _) =
        diag.iter().enumerate().fold((0, -1.0), |acc, (i, &x)| if x.abs() > acc.1 { (i, x.abs()) } else { acc });
    let v = Vector4::from_fn(|i, _| {
        if i == j {
            diag[j]
        } else {
            let sign = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
            sign * minor3(&m, others(i), others(j))
        }
    });
    let scale = lambda0.abs().max(f64::MIN_POSITIVE);
    // a simple eigenvalue gives |adj| ~ Π|λᵢ − λ| ≫ rounding; a multiple one gives ~0
    if !(v.norm() > 1e-10 * scale * scale * scale && v.iter().all(|x| x.is_finite())) {
        return None;
    }
    Some((v, lambda))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::{dcm_from_rotation_vector, principal_angle, small_angle_vector};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, StandardNormal};

    /// One arcsecond [rad].
    const ARCSEC: f64 = std::f64::consts::PI / (180.0 * 3600.0);

    fn stars() -> [Vector3<f64>; 4] {
        [
            Vector3::new(0.1, 0.2, 1.0).normalize(),
            Vector3::new(-0.3, 0.1, 1.0).normalize(),
            Vector3::new(0.2, -0.35, 1.0).normalize(),
            Vector3::new(-0.1, -0.1, 1.0).normalize(),
        ]
    }

    /// Truth: exact vectors s = A v have the exact solution A (Wahba); tolerance 1e-9 rad.
    #[test]
    fn exact_on_exact_vectors() {
        for case in 0..40 {
            let f = case as f64;
            let a =
                dcm_from_rotation_vector(&Vector3::new((0.7 * f).sin() * 3.0, (1.3 * f).cos() * 2.0, 0.37 * f % 3.1));
            let s: Vec<_> = stars().to_vec();
            let v: Vec<_> = s.iter().map(|si| a.transpose() * si).collect();
            let n = 2 + case % 3;
            let sol = solve(&s[..n], &v[..n], &vec![1.0; n]).unwrap();
            let err = principal_angle(&sol.a_bn, &a);
            assert!(err < 1e-9, "case {case}: {err:e} rad");
            assert!(sol.loss.abs() < 1e-9);
        }
    }

    /// Truth: the full symmetric eigen-decomposition of K. For noisy star sets (2 to 4 stars,
    /// 10″ and 1° noise, the GNC's weights 1/σ² and unit weights) at 2000 random attitudes,
    /// including rotations near 180°, the direct eigen-pair gives the same quaternion to
    /// 1e-12 and the same λ_max to 1e-13 relative.
    #[test]
    fn direct_eigenpair_equals_decomposition() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut worst_q: f64 = 0.0;
        let mut worst_l: f64 = 0.0;
        for case in 0..2000 {
            let axis: Vector3<f64> = Vector3::from_fn(|_, _| StandardNormal.sample(&mut rng));
            let angle = if case % 10 == 0 {
                std::f64::consts::PI - 1e-6 * case as f64
            } else {
                3.0 * (case as f64 * 0.37).sin()
            };
            let a = dcm_from_rotation_vector(&(axis.normalize() * angle));
            let n = 2 + case % 3;
            let noise = if case % 2 == 0 { 10.0 * ARCSEC } else { 1f64.to_radians() };
            let s: Vec<Vector3<f64>> = stars()[..n]
                .iter()
                .map(|si| {
                    let e: Vector3<f64> = Vector3::from_fn(|_, _| StandardNormal.sample(&mut rng));
                    (si + e * noise).normalize()
                })
                .collect();
            let v: Vec<Vector3<f64>> = stars()[..n].iter().map(|si| a.transpose() * si).collect();
            let w = if case % 4 < 2 { 1.0 / (noise * noise) } else { 1.0 };
            let sol = solve(&s, &v, &vec![w; n]).unwrap();
            // the same K, decomposed
            let mut b = Matrix3::zeros();
            let mut z = Vector3::zeros();
            for i in 0..n {
                b += w * s[i] * v[i].transpose();
                z += w * s[i].cross(&v[i]);
            }
            let sigma = b.trace();
            let mut k = Matrix4::zeros();
            k.fixed_view_mut::<3, 3>(0, 0).copy_from(&(b + b.transpose() - sigma * Matrix3::identity()));
            k.fixed_view_mut::<3, 1>(0, 3).copy_from(&z);
            k.fixed_view_mut::<1, 3>(3, 0).copy_from(&z.transpose());
            k[(3, 3)] = sigma;
            let (q, l) = largest_eigenpair_by_decomposition(&k);
            let mut q = Quat(q).normalized();
            if q.scalar() < 0.0 {
                q = Quat(-q.0);
            }
            let lambda0 = w * n as f64;
            worst_q = worst_q.max((q.0 - sol.q_bn.0).norm());
            worst_l = worst_l.max(((lambda0 - sol.loss) - l).abs() / lambda0);
        }
        eprintln!("direct vs decomposition: quaternion {worst_q:.1e}, λ_max {worst_l:.1e} relative");
        assert!(worst_q < 1e-12 && worst_l < 1e-13, "{worst_q:e} {worst_l:e}");
    }

    /// `solve_quaternion` is `solve`'s quaternion to 1e-12 (and None in the same cases) for unit
    /// vectors: noisy sets of 2 to 4 stars at 500 attitudes.
    #[test]
    fn quaternion_alone_is_the_solution_s() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        for case in 0..500 {
            let axis: Vector3<f64> = Vector3::from_fn(|_, _| StandardNormal.sample(&mut rng));
            let a = dcm_from_rotation_vector(&(axis.normalize() * 3.0 * (case as f64 * 0.37).sin()));
            let n = 2 + case % 3;
            let s: Vec<Vector3<f64>> = stars()[..n]
                .iter()
                .map(|si| {
                    let e: Vector3<f64> = Vector3::from_fn(|_, _| StandardNormal.sample(&mut rng));
                    (si + e * 10.0 * ARCSEC).normalize()
                })
                .collect();
            let v: Vec<Vector3<f64>> = stars()[..n].iter().map(|si| a.transpose() * si).collect();
            let w = vec![1.0; n];
            let (q, full) = (solve_quaternion(&s, &v, &w).unwrap(), solve(&s, &v, &w).unwrap().q_bn);
            assert!((q.0 - full.0).amax() < 1e-12, "{q:?} {full:?}");
        }
        let s = stars();
        assert_eq!(solve_quaternion(&[s[0], s[0]], &[s[0], s[0]], &[1.0, 1.0]), None);
    }

    /// Truth: the problem statement — fewer than two, or parallel, vectors are refused.
    #[test]
    fn degenerate_sets_are_refused() {
        let s = stars();
        assert!(solve(&s[..1], &s[..1], &[1.0]).is_none());
        assert!(solve(&[s[0], s[0]], &[s[0], s[0]], &[1.0, 1.0]).is_none());
        assert!(solve(&[s[0], -s[0]], &[s[0], -s[0]], &[1.0, 1.0]).is_none());
        let nan = Vector3::new(f64::NAN, 0.0, 1.0);
        assert!(solve(&[s[0], nan], &[s[0], s[1]], &[1.0, 1.0]).is_none());
        assert!(solve(&[s[0], Vector3::zeros()], &[s[0], s[1]], &[1.0, 1.0]).is_none());
    }

    /// Truth: Monte Carlo against the theoretical covariance (Σ aᵢ(I − sᵢsᵢᵀ))⁻¹ (M&C §5.5).
    /// 4000 samples, σ = 10″; each element of the sample covariance within 10 % of the
    /// largest theoretical element (sampling error ≈ √(2/N) ≈ 2.2 % on the diagonal).
    #[test]
    fn noisy_covariance_matches_theory() {
        let sigma = 10.0 * ARCSEC;
        let a_true = dcm_from_rotation_vector(&Vector3::new(0.4, -1.2, 2.0));
        let s_true = stars();
        let v: Vec<_> = s_true.iter().map(|si| a_true.transpose() * si).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n_mc = 4000;
        let mut sum = Matrix3::zeros();
        let mut theory = Matrix3::zeros();
        for _ in 0..n_mc {
            let s: Vec<_> = s_true
                .iter()
                .map(|si| {
                    let e: Vector3<f64> = Vector3::from_fn(|_, _| StandardNormal.sample(&mut rng));
                    let perp = (e - si * si.dot(&e)) * sigma;
                    (si + perp).normalize()
                })
                .collect();
            let sol = solve(&s, &v, &[1.0 / (sigma * sigma); 4]).unwrap();
            // A_true = (I − [δα×]) A_est  ⇒  δα = small_angle_vector(A_true A_estᵀ)
            let da = small_angle_vector(&(a_true * sol.a_bn.transpose()));
            sum += da * da.transpose();
            theory = sol.cov_b_rad2;
        }
        let sample = sum / n_mc as f64;
        let scale = theory.abs().max();
        let diff = (sample - theory).abs().max();
        assert!(diff < 0.10 * scale, "sample {sample:e}\ntheory {theory:e}");
    }
}
